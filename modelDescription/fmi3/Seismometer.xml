<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Seismometer" instantiationToken="{855f4399-69c2-5e0b-9e73-4a8869b3926c}" description="Seismometer (Guralp CMG-3T) as the band-pass H(s) = s/(s+a) b/(s+b) on the acceleration, a = 2 pi f_low, b = 2 pi f_high; velocity output in volts" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Seismometer" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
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
    <Float64 name="f_low" valueReference="0" description="Lower corner frequency of the band-pass (below f_high)" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" max="1" start="0.01"/>
    <Float64 name="f_high" valueReference="1" description="Upper corner frequency of the band-pass (above f_low)" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="2" max="100000" start="100"/>
    <Float64 name="sensitivity" valueReference="2" description="Velocity sensitivity" causality="parameter" variability="tunable" initial="exact" unit="V.s/m" start="2000"/>
    <Float64 name="a" valueReference="3" description="Acceleration at the sensor" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="a_meas" valueReference="4" description="Measured (band-passed) acceleration" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="v_meas" valueReference="5" description="Measured (band-passed) velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="volt" valueReference="6" description="Velocity output voltage: sensitivity times v_meas" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="time" valueReference="7" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
  </ModelStructure>
</fmiModelDescription>
