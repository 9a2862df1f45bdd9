<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="SkyhookFeedback" instantiationToken="{dec53f04-dc2c-5aba-8c2b-b3b2d29692d2}" description="VIBISIO sky-hook feedback f_c = sat(-g H~(s) a_meas + f_ff) with the pseudo-integrator H~(s) = s/(s^2 + 2 xi w s + w^2), w = 2 pi f_int [3.41]" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="SkyhookFeedback" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialisation, resets, step-size changes"/>
    <Category name="logStatusWarning" description="Calls that returned fmi3Warning"/>
    <Category name="logStatusError" description="Calls that returned fmi3Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi3Fatal, with the reason"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.0001"/>
  <ModelVariables>
    <Float64 name="g" valueReference="0" description="Sky-hook gain: force per measured absolute velocity" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" start="824.83"/>
    <Float64 name="xi" valueReference="1" description="Damping ratio of the pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.000001" start="0.707"/>
    <Float64 name="f_int" valueReference="2" description="Corner frequency of the pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.01"/>
    <Float64 name="f_sat" valueReference="3" description="Saturation of the total force; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Float64 name="a_meas" valueReference="4" description="Measured VIBISIO acceleration" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="f_ff" valueReference="5" description="Feedforward force added before the saturation" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c" valueReference="6" description="Actuator force command, saturated" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_demand" valueReference="7" description="Force demanded before the saturation" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Boolean name="saturated" valueReference="8" description="Whether the demand exceeds the saturation" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="time" valueReference="9" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies="5"/>
    <Output valueReference="7" dependencies="5"/>
    <Output valueReference="8" dependencies="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
  </ModelStructure>
</fmiModelDescription>
