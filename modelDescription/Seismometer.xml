<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Seismometer" guid="{855f4399-69c2-5e0b-9e73-4a8869b3926c}" description="Seismometer (Guralp CMG-3T) as the band-pass H(s) = s/(s+a) b/(s+b) on the acceleration, a = 2 pi f_low, b = 2 pi f_high; velocity output in volts" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Seismometer" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="V.s/m">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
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
    <ScalarVariable name="f_low" valueReference="0" description="Lower corner frequency of the band-pass (below f_high)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" max="1" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="f_high" valueReference="1" description="Upper corner frequency of the band-pass (above f_low)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="2" max="100000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="sensitivity" valueReference="2" description="Velocity sensitivity" causality="parameter" variability="tunable" initial="exact">
      <Real unit="V.s/m" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="a" valueReference="3" description="Acceleration at the sensor" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="a_meas" valueReference="4" description="Measured (band-passed) acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="v_meas" valueReference="5" description="Measured (band-passed) velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="volt" valueReference="6" description="Velocity output voltage: sensitivity times v_meas" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
