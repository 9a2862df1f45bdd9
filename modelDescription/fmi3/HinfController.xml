<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="HinfController" instantiationToken="{12d377f4-36e1-5f53-9ffc-f1c3a58065cf}" description="MPLAT controller f_c = sat(K(s) d_meas), K read from resources/hinf_controller.json (state space or transfer function; replace the file, or run `mvms hinf --fmu`, to use another design). The shipped K is the project's H-infinity design for Mvms2Dof in sensor mode (`mvms hinf` with its default weights); design = 2 takes resources/hinf_controller_condensed_cb.json instead, the project's design for MvmsCondensedCB" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="HinfController" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="V.s/m">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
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
    <Float64 name="f_sat" valueReference="0" description="Saturation of the force command; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Float64 name="d_meas" valueReference="1" description="Measured MPLAT displacement" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="f_c" valueReference="2" description="MPLAT actuator force command, saturated" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_demand" valueReference="3" description="Force demanded before the saturation" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Boolean name="saturated" valueReference="4" description="Whether the demand exceeds the saturation" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="design" valueReference="5" description="Which controller file: 1 resources/hinf_controller.json (the design for Mvms2Dof, or what `mvms hinf --fmu` put there), 2 resources/hinf_controller_condensed_cb.json (the project's design for MvmsCondensedCB)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="m_mplat" valueReference="6" description="Mass of the MPLAT with the IUT, for the force estimate" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" start="67.1"/>
    <Float64 name="sensitivity" valueReference="7" description="Velocity sensitivity of the VIBISIO seismometer read at volt" causality="parameter" variability="fixed" initial="exact" unit="V.s/m" min="0.000000001" start="2000"/>
    <Float64 name="f_low" valueReference="8" description="Lower corner of the VIBISIO seismometer's band-pass, which the estimate undoes" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" max="1" start="0.01"/>
    <Float64 name="f_high" valueReference="9" description="Upper corner of the VIBISIO seismometer's band-pass, which the estimate undoes" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="2" max="100000" start="100"/>
    <Float64 name="f_estimate" valueReference="10" description="Corner of the four-pole low-pass behind the estimate's differentiations (its phase at f is 4 atan(f / f_estimate)); keep 2 pi f_estimate h below about 0.3 for a communication step h" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="500"/>
    <Float64 name="volt" valueReference="11" description="Voltage of the seismometer on the VIBISIO along this axis (Seismometer)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="f_iut_est" valueReference="12" description="IUT force measured: m_mplat (a_VIBISIO + d_meas'') - f_c" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="time" valueReference="13" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="12"/>
  </ModelStructure>
</fmiModelDescription>
