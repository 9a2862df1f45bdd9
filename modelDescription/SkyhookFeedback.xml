<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SkyhookFeedback" guid="{dec53f04-dc2c-5aba-8c2b-b3b2d29692d2}" description="VIBISIO sky-hook feedback f_c = sat(-g H~(s) a_meas + f_ff) with the pseudo-integrator H~(s) = s/(s^2 + 2 xi w s + w^2), w = 2 pi f_int [3.41]" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SkyhookFeedback" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialisation, resets, step-size changes"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal, with the reason"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="g" valueReference="0" description="Sky-hook gain: force per measured absolute velocity" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" start="824.83"/>
    </ScalarVariable>
    <ScalarVariable name="xi" valueReference="1" description="Damping ratio of the pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.000001" start="0.707"/>
    </ScalarVariable>
    <ScalarVariable name="f_int" valueReference="2" description="Corner frequency of the pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat" valueReference="3" description="Saturation of the total force; 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="a_meas" valueReference="4" description="Measured VIBISIO acceleration" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_ff" valueReference="5" description="Feedforward force added before the saturation" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c" valueReference="6" description="Actuator force command, saturated" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_demand" valueReference="7" description="Force demanded before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="saturated" valueReference="8" description="Whether the demand exceeds the saturation" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="6"/>
      <Unknown index="8" dependencies="6"/>
      <Unknown index="9" dependencies="6"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
