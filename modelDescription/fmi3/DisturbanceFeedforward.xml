<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="DisturbanceFeedforward" instantiationToken="{8eab30ae-8178-53e6-aabc-562a9595c1f5}" description="VIBISIO disturbance feedforward FF(s) = -1/(s+alpha) (c1_hat + k1_hat/(s+alpha)) on the measured ground acceleration [3.54]; c1_hat = k1_hat = 0 switches it off" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="DisturbanceFeedforward" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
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
    <Float64 name="alpha" valueReference="0" description="Leak of the two integrators" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0.000001" start="1.3131857292005336"/>
    <Float64 name="c1_hat" valueReference="1" description="Estimate of the VIBISIO damping c1" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="92.3824"/>
    <Float64 name="k1_hat" valueReference="2" description="Estimate of the VIBISIO stiffness k1" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0" start="2500"/>
    <Float64 name="a0_meas" valueReference="3" description="Measured ground acceleration" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="f_ff" valueReference="4" description="Feedforward force demand" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="time" valueReference="5" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="4"/>
  </ModelStructure>
</fmiModelDescription>
