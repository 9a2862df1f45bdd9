<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Mvms2Dof" instantiationToken="{c8ac83e8-4587-57dd-8488-efdc8c47d2aa}" description="MVMS 2DoF equivalent plant of the vertical axis (VIBISIO m1, MPLAT m2), optional large ground mass (3DoF), force or voltage-driven voice-coil actuators; exact zero-order-hold stepping" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Mvms2Dof" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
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
    <Unit name="kg">
      <BaseUnit kg="1"/>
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
    <EnumerationType name="Damping" description="Damping model of the isolators">
      <Item name="viscous" value="1" description="dashpots c1, c2"/>
      <Item name="rayleigh" value="2" description="C = alpha M + beta K"/>
      <Item name="modal" value="3" description="ratio xi on every mode"/>
    </EnumerationType>
    <EnumerationType name="Excitation" description="How the ground acceleration a0 enters the plant">
      <Item name="relative" value="1" description="coordinates relative to the ground, exact"/>
      <Item name="large_mass" value="2" description="large ground mass on a soft spring driven by m0 a0"/>
    </EnumerationType>
    <EnumerationType name="Actuators" description="What drives the voice-coil actuators">
      <Item name="force" value="1" description="inputs f_c1, f_c2 are forces, saturated at f_sat"/>
      <Item name="voltage" value="2" description="inputs e1, e2 are coil voltages; coil currents are states"/>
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
    <Float64 name="m1" valueReference="0" description="VIBISIO mass" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.001" start="202.5"/>
    <Float64 name="m2" valueReference="1" description="MPLAT mass" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.001" start="67.1"/>
    <Float64 name="k1" valueReference="2" description="VIBISIO Minus-K vertical stiffness" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0.001" start="2500"/>
    <Float64 name="k2" valueReference="3" description="MPLAT Minus-K vertical stiffness" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0.001" start="1499"/>
    <Enumeration name="damping" valueReference="4" description="Damping model: viscous (c1, c2), rayleigh (alpha, beta or from xi, f_m, f_n) or modal (xi)" causality="parameter" variability="fixed" initial="exact" declaredType="Damping" start="1"/>
    <Float64 name="c1" valueReference="5" description="Viscous damping ground-VIBISIO" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="92.3824"/>
    <Float64 name="c2" valueReference="6" description="Viscous damping VIBISIO-MPLAT" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="41.2"/>
    <Float64 name="rayleigh_alpha" valueReference="7" description="Rayleigh mass-proportional coefficient alpha [2.26]" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.174"/>
    <Float64 name="rayleigh_beta" valueReference="8" description="Rayleigh stiffness-proportional coefficient beta [2.26]" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.012243"/>
    <Float64 name="xi" valueReference="9" description="Damping ratio: of every mode (modal), or at f_m and f_n (rayleigh with rayleigh_from_xi)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0.05"/>
    <Boolean name="rayleigh_from_xi" valueReference="10" description="Rayleigh: compute alpha and beta from xi, f_m, f_n instead of taking them as given" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="f_m" valueReference="11" description="First frequency of constant damping ratio for Rayleigh damping" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.4"/>
    <Float64 name="f_n" valueReference="12" description="Second frequency of constant damping ratio for Rayleigh damping" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.9"/>
    <Enumeration name="excitation" valueReference="13" description="Ground excitation: relative coordinates (exact) or large mass (3DoF)" causality="parameter" variability="fixed" initial="exact" declaredType="Excitation" start="1"/>
    <Float64 name="mass_ratio" valueReference="14" description="Large mass m0 over the structure mass m1 + m2" causality="parameter" variability="fixed" initial="exact" unit="1" min="1" max="1000000000" start="1000000"/>
    <Float64 name="k0" valueReference="15" description="Soft spring holding the large mass (removes the rigid-body mode)" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0.000001" start="1"/>
    <Enumeration name="actuators" valueReference="16" description="Actuator inputs: forces or coil voltages" causality="parameter" variability="fixed" initial="exact" declaredType="Actuators" start="1"/>
    <Float64 name="L" valueReference="17" description="Coil inductance (time constant L/R = 0.1 ms)" causality="parameter" variability="fixed" initial="exact" unit="H" min="0.000000001" start="0.0006"/>
    <Float64 name="R" valueReference="18" description="Coil resistance" causality="parameter" variability="fixed" initial="exact" unit="Ohm" min="0.000001" start="6"/>
    <Float64 name="mu" valueReference="19" description="Force constant, also the back-EMF constant in V s/m" causality="parameter" variability="fixed" initial="exact" unit="N/A" min="0.000001" start="2.5"/>
    <Float64 name="f_sat" valueReference="20" description="Saturation of each actuator force in force mode; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Float64 name="a0" valueReference="21" description="Ground acceleration" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="f_c1" valueReference="22" description="VIBISIO actuator force demand (force mode)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c2" valueReference="23" description="MPLAT actuator force demand (force mode)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_iut" valueReference="24" description="Force of the item under test on the MPLAT" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="e1" valueReference="25" description="VIBISIO actuator coil voltage (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e2" valueReference="26" description="MPLAT actuator coil voltage (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="a1" valueReference="27" description="VIBISIO absolute acceleration" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="a2" valueReference="28" description="MPLAT absolute acceleration" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="v1" valueReference="29" description="VIBISIO absolute velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v2" valueReference="30" description="MPLAT absolute velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="u1" valueReference="31" description="VIBISIO absolute displacement" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="u2" valueReference="32" description="MPLAT absolute displacement" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="d_mplat" valueReference="33" description="MPLAT displacement relative to the VIBISIO, u2 - u1 (what the interferometers see)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="f_act1" valueReference="34" description="Force actually applied by the VIBISIO actuator" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act2" valueReference="35" description="Force actually applied by the MPLAT actuator" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="i1" valueReference="36" description="VIBISIO coil current (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i2" valueReference="37" description="MPLAT coil current (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="u0" valueReference="38" description="Ground displacement" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="v0" valueReference="39" description="Ground velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="a_base" valueReference="40" description="Ground acceleration as the plant sees it (the large mass lags a0 slightly)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="time" valueReference="41" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="27" dependencies="22 23"/>
    <Output valueReference="28" dependencies="23 24"/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies="22"/>
    <Output valueReference="35" dependencies="23"/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies="21 22"/>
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
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
  </ModelStructure>
</fmiModelDescription>
