<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="GroundNoise" instantiationToken="{15a96815-9f10-5ce0-8e86-10a86266f40c}" description="Band-limited white ground acceleration (Simulink Band-Limited White Noise semantics): a seeded Gaussian sample of variance noise_power/sample_time held over each sample_time, scaled by k" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="GroundNoise" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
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
  <DefaultExperiment startTime="0" stopTime="1000" stepSize="0.0001"/>
  <ModelVariables>
    <Float64 name="noise_power" valueReference="0" description="Height of the power spectral density of the unscaled noise, per Hz" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="1"/>
    <Float64 name="sample_time" valueReference="1" description="Time each sample is held (1/fs)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000000001" start="0.01"/>
    <Float64 name="k" valueReference="2" description="Scale from the unit noise to the ground acceleration" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="0.00045"/>
    <Int32 name="seed" valueReference="3" description="Seed of the noise" causality="parameter" variability="fixed" initial="exact" start="1"/>
    <Float64 name="a0" valueReference="4" description="Ground acceleration" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="time" valueReference="5" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="4"/>
  </ModelStructure>
</fmiModelDescription>
