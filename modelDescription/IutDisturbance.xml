<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="IutDisturbance" guid="{58676eb5-14d2-52f9-999b-1ba41cc1b16d}" description="IUT force: seeded uniform random samples in [f_min, f_max] held over sample_time, a harmonic unbalance amplitude sin(2 pi frequency t + phase), a multisine of `sines` sines of sine_amplitude at f_k = f_first (f_last/f_first)^(k/(sines-1)) with Schroeder phases -pi k (k+1) / sines, or their sum" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="IutDisturbance" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal, with the reason"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="100" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="random" valueReference="0" description="Include the random part" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="f_min" valueReference="1" description="Lower bound of the random force [3.75]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.00001"/>
    </ScalarVariable>
    <ScalarVariable name="f_max" valueReference="2" description="Upper bound of the random force" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="sample_time" valueReference="3" description="Time each random sample is held" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.000000001" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="4" description="Seed of the random part" causality="parameter" variability="fixed" initial="exact">
      <Integer start="2"/>
    </ScalarVariable>
    <ScalarVariable name="harmonic" valueReference="5" description="Include the harmonic (unbalance) part" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="amplitude" valueReference="6" description="Amplitude of the harmonic force" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="frequency" valueReference="7" description="Frequency of the harmonic force" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" max="1000000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="phase" valueReference="8" description="Phase of the harmonic force at t = 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_iut" valueReference="9" description="Force of the item under test" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="multisine" valueReference="10" description="Include the multisine" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="sines" valueReference="11" description="Number of sines in the multisine" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="1000" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="f_first" valueReference="12" description="Frequency of the multisine's first sine" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" max="1000000" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="f_last" valueReference="13" description="Frequency of the multisine's last sine (log-spaced from f_first, above it when sines &gt; 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" max="1000000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="sine_amplitude" valueReference="14" description="Amplitude of each sine of the multisine" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" start="0.01"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
