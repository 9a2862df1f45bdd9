<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Interferometer" instantiationToken="{8048342b-ca65-59fd-acca-c9e64486101b}" description="Interferometer: high-pass H_int(s) = s/(s+h), h = 2 pi f_high_pass, plus measurement noise uniform in +-noise, a new seeded sample every sample_time" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Interferometer" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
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
    <Float64 name="f_high_pass" valueReference="0" description="Corner frequency of the high-pass" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.001"/>
    <Float64 name="noise" valueReference="1" description="Amplitude of the uniform measurement noise (0 switches it off)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.000000001"/>
    <Float64 name="sample_time" valueReference="2" description="Time each noise sample is held" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000000001" start="0.0001"/>
    <Int32 name="seed" valueReference="3" description="Seed of the noise" causality="parameter" variability="fixed" initial="exact" start="3"/>
    <Float64 name="d" valueReference="4" description="Displacement seen by the interferometer" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="d_meas" valueReference="5" description="Measured displacement" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="time" valueReference="6" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="4"/>
    <InitialUnknown valueReference="5"/>
  </ModelStructure>
</fmiModelDescription>
