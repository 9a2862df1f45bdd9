<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="IutDisturbance" instantiationToken="{58676eb5-14d2-52f9-999b-1ba41cc1b16d}" description="IUT force: seeded uniform random samples in [f_min, f_max] held over sample_time, a harmonic unbalance amplitude sin(2 pi frequency t + phase), a multisine of `sines` sines of sine_amplitude at f_k = f_first (f_last/f_first)^(k/(sines-1)) with Schroeder phases -pi k (k+1) / sines, or their sum" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="IutDisturbance" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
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
  <DefaultExperiment startTime="0" stopTime="100" stepSize="0.0001"/>
  <ModelVariables>
    <Boolean name="random" valueReference="0" description="Include the random part" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="f_min" valueReference="1" description="Lower bound of the random force [3.75]" causality="parameter" variability="fixed" initial="exact" unit="N" start="0.00001"/>
    <Float64 name="f_max" valueReference="2" description="Upper bound of the random force" causality="parameter" variability="fixed" initial="exact" unit="N" start="0.1"/>
    <Float64 name="sample_time" valueReference="3" description="Time each random sample is held" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000000001" start="0.01"/>
    <Int32 name="seed" valueReference="4" description="Seed of the random part" causality="parameter" variability="fixed" initial="exact" start="2"/>
    <Boolean name="harmonic" valueReference="5" description="Include the harmonic (unbalance) part" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="amplitude" valueReference="6" description="Amplitude of the harmonic force" causality="parameter" variability="tunable" initial="exact" unit="N" start="0.01"/>
    <Float64 name="frequency" valueReference="7" description="Frequency of the harmonic force" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0" max="1000000" start="10"/>
    <Float64 name="phase" valueReference="8" description="Phase of the harmonic force at t = 0" causality="parameter" variability="fixed" initial="exact" unit="rad" start="0"/>
    <Float64 name="f_iut" valueReference="9" description="Force of the item under test" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Boolean name="multisine" valueReference="10" description="Include the multisine" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Int32 name="sines" valueReference="11" description="Number of sines in the multisine" causality="parameter" variability="fixed" initial="exact" min="1" max="1000" start="8"/>
    <Float64 name="f_first" valueReference="12" description="Frequency of the multisine's first sine" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" max="1000000" start="0.03"/>
    <Float64 name="f_last" valueReference="13" description="Frequency of the multisine's last sine (log-spaced from f_first, above it when sines &gt; 1)" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" max="1000000" start="10"/>
    <Float64 name="sine_amplitude" valueReference="14" description="Amplitude of each sine of the multisine" causality="parameter" variability="tunable" initial="exact" unit="N" start="0.01"/>
    <Float64 name="time" valueReference="15" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="9"/>
  </ModelStructure>
</fmiModelDescription>
