<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="MvmsCondensedCB" instantiationToken="{7d2e1c86-62ab-58cf-907e-031b5a2d7999}" description="MVMS condensed Craig-Bampton plant of the vertical axis (MPLAT, VIBISIO and base plus 11 modal DoFs of the reference model, read from resources/mvms_condensed_cb.plant), large mass on the base, modal, Rayleigh or viscous damping, force or voltage-driven actuators; exact zero-order-hold stepping in modal form" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="MvmsCondensedCB" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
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
    <Unit name="N/A">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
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
  <TypeDefinitions>
    <EnumerationType name="Damping" description="Damping model of the structure">
      <Item name="viscous" value="1" description="dashpots c1, c2 along the two actuators"/>
      <Item name="rayleigh" value="2" description="C = alpha M + beta K of the structure"/>
      <Item name="modal" value="3" description="ratio xi on every mode of the plant with its large mass"/>
      <Item name="fixed_interface" value="4" description="ratio xi on the Craig-Bampton modal DoFs only, Damp_CB of [2.2]"/>
      <Item name="matrix" value="5" description="the damping matrix of the plant file (user plants)"/>
    </EnumerationType>
    <EnumerationType name="Excitation" description="How the ground acceleration a0 enters the plant">
      <Item name="relative" value="1" description="coordinates relative to the ground, exact"/>
      <Item name="large_mass" value="2" description="large ground mass on a soft spring driven by m0 a0"/>
    </EnumerationType>
    <EnumerationType name="Actuators" description="What drives the voice-coil actuators">
      <Item name="force" value="1" description="inputs f_c1, f_c2 are forces, saturated at f_sat"/>
      <Item name="voltage" value="2" description="inputs e1, e2 are coil voltages; coil currents are states"/>
    </EnumerationType>
    <EnumerationType name="Stepping" description="How the exact zero-order hold is evaluated">
      <Item name="modal" value="1" description="real block-diagonal modal form, cost n (m + p) per step"/>
      <Item name="dense" value="2" description="dense Ad, Bd (the reference), cost n (n + m + p) per step"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialisation, resets, step-size changes"/>
    <Category name="logStatusWarning" description="Calls that returned fmi3Warning"/>
    <Category name="logStatusError" description="Calls that returned fmi3Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi3Fatal, with the reason"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.0001"/>
  <ModelVariables>
    <Enumeration name="damping" valueReference="0" description="Damping model: viscous (c1, c2 along the actuators), rayleigh (alpha, beta or from xi, f_m, f_n), modal (xi on every mode) or fixed_interface (xi on the 11 modal DoFs, [2.2])" causality="parameter" variability="fixed" initial="exact" declaredType="Damping" start="3"/>
    <Float64 name="c1" valueReference="1" description="Viscous damping ground-VIBISIO (along the VIBISIO actuator)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="92.3824"/>
    <Float64 name="c2" valueReference="2" description="Viscous damping VIBISIO-MPLAT (along the MPLAT actuator)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="41.2"/>
    <Float64 name="rayleigh_alpha" valueReference="3" description="Rayleigh mass-proportional coefficient alpha [2.26]" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.174"/>
    <Float64 name="rayleigh_beta" valueReference="4" description="Rayleigh stiffness-proportional coefficient beta [2.26]" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.012243"/>
    <Float64 name="xi" valueReference="5" description="Damping ratio: of every mode (modal), of the modal DoFs (fixed_interface), or at f_m and f_n (rayleigh with rayleigh_from_xi)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0.05"/>
    <Boolean name="rayleigh_from_xi" valueReference="6" description="Rayleigh: compute alpha and beta from xi, f_m, f_n instead of taking them as given" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="f_m" valueReference="7" description="First frequency of constant damping ratio for Rayleigh damping" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.4"/>
    <Float64 name="f_n" valueReference="8" description="Second frequency of constant damping ratio for Rayleigh damping" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.9"/>
    <Enumeration name="excitation" valueReference="9" description="Ground excitation: the condensed model is driven through the large mass on its base (large_mass)" causality="parameter" variability="fixed" initial="exact" declaredType="Excitation" start="2"/>
    <Float64 name="mass_ratio" valueReference="10" description="Large mass over the structure's mass" causality="parameter" variability="fixed" initial="exact" unit="1" min="1" max="1000000000" start="1000000"/>
    <Float64 name="k0" valueReference="11" description="Soft spring holding the large mass" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0.000001" start="1"/>
    <Enumeration name="actuators" valueReference="12" description="Actuator inputs: forces or coil voltages" causality="parameter" variability="fixed" initial="exact" declaredType="Actuators" start="1"/>
    <Float64 name="L" valueReference="13" description="Coil inductance" causality="parameter" variability="fixed" initial="exact" unit="H" min="0.000000001" start="0.0006"/>
    <Float64 name="R" valueReference="14" description="Coil resistance" causality="parameter" variability="fixed" initial="exact" unit="Ohm" min="0.000001" start="6"/>
    <Float64 name="mu" valueReference="15" description="Force constant, also the back-EMF constant in V s/m" causality="parameter" variability="fixed" initial="exact" unit="N/A" min="0.000001" start="2.5"/>
    <Float64 name="f_sat" valueReference="16" description="Saturation of each actuator force in force mode; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Enumeration name="stepping" valueReference="17" description="Evaluation of the zero-order hold: modal form (fast) or dense (reference)" causality="parameter" variability="fixed" initial="exact" declaredType="Stepping" start="1"/>
    <Float64 name="a0" valueReference="18" description="Ground acceleration" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="f_c1" valueReference="19" description="VIBISIO actuator force demand (force mode)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c2" valueReference="20" description="MPLAT actuator force demand (force mode)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_iut" valueReference="21" description="Force of the item under test on the MPLAT" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="e1" valueReference="22" description="VIBISIO actuator coil voltage (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e2" valueReference="23" description="MPLAT actuator coil voltage (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="a1" valueReference="24" description="VIBISIO absolute acceleration" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="a2" valueReference="25" description="MPLAT absolute acceleration" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="v1" valueReference="26" description="VIBISIO absolute velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v2" valueReference="27" description="MPLAT absolute velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="u1" valueReference="28" description="VIBISIO absolute displacement" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="u2" valueReference="29" description="MPLAT absolute displacement" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="d_mplat" valueReference="30" description="MPLAT displacement relative to the VIBISIO, u2 - u1 (what the interferometers see)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="f_act1" valueReference="31" description="Force actually applied by the VIBISIO actuator" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act2" valueReference="32" description="Force actually applied by the MPLAT actuator" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="i1" valueReference="33" description="VIBISIO coil current (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i2" valueReference="34" description="MPLAT coil current (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="u0" valueReference="35" description="Ground displacement" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="v0" valueReference="36" description="Ground velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="a_base" valueReference="37" description="Ground acceleration as the plant sees it (the large mass lags a0 slightly)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="time" valueReference="38" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="24" dependencies="18 19 20 21"/>
    <Output valueReference="25" dependencies="18 19 20 21"/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies="19"/>
    <Output valueReference="32" dependencies="20"/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies="18 19 20 21"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="34"/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
  </ModelStructure>
</fmiModelDescription>
