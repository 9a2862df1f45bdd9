<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MvmsCondensedCB" guid="{7d2e1c86-62ab-58cf-907e-031b5a2d7999}" description="MVMS condensed Craig-Bampton plant of the vertical axis (MPLAT, VIBISIO and base plus 11 modal DoFs of the reference model, read from resources/mvms_condensed_cb.plant), large mass on the base, modal, Rayleigh or viscous damping, force or voltage-driven actuators; exact zero-order-hold stepping in modal form" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="MvmsCondensedCB" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialisation, resets, step-size changes"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal, with the reason"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="damping" valueReference="0" description="Damping model: viscous (c1, c2 along the actuators), rayleigh (alpha, beta or from xi, f_m, f_n), modal (xi on every mode) or fixed_interface (xi on the 11 modal DoFs, [2.2]). Damping: 1 = viscous (dashpots c1, c2 along the two actuators), 2 = rayleigh (C = alpha M + beta K of the structure), 3 = modal (ratio xi on every mode of the plant with its large mass), 4 = fixed_interface (ratio xi on the Craig-Bampton modal DoFs only, Damp_CB of [2.2]), 5 = matrix (the damping matrix of the plant file (user plants))" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="5" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="c1" valueReference="1" description="Viscous damping ground-VIBISIO (along the VIBISIO actuator)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="92.3824"/>
    </ScalarVariable>
    <ScalarVariable name="c2" valueReference="2" description="Viscous damping VIBISIO-MPLAT (along the MPLAT actuator)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="41.2"/>
    </ScalarVariable>
    <ScalarVariable name="rayleigh_alpha" valueReference="3" description="Rayleigh mass-proportional coefficient alpha [2.26]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="0.174"/>
    </ScalarVariable>
    <ScalarVariable name="rayleigh_beta" valueReference="4" description="Rayleigh stiffness-proportional coefficient beta [2.26]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.012243"/>
    </ScalarVariable>
    <ScalarVariable name="xi" valueReference="5" description="Damping ratio: of every mode (modal), of the modal DoFs (fixed_interface), or at f_m and f_n (rayleigh with rayleigh_from_xi)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="rayleigh_from_xi" valueReference="6" description="Rayleigh: compute alpha and beta from xi, f_m, f_n instead of taking them as given" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="f_m" valueReference="7" description="First frequency of constant damping ratio for Rayleigh damping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="f_n" valueReference="8" description="Second frequency of constant damping ratio for Rayleigh damping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="excitation" valueReference="9" description="Ground excitation: the condensed model is driven through the large mass on its base (large_mass). Excitation: 1 = relative (coordinates relative to the ground, exact), 2 = large_mass (large ground mass on a soft spring driven by m0 a0)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="mass_ratio" valueReference="10" description="Large mass over the structure's mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1" max="1000000000" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="k0" valueReference="11" description="Soft spring holding the large mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.000001" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="actuators" valueReference="12" description="Actuator inputs: forces or coil voltages. Actuators: 1 = force (inputs f_c1, f_c2 are forces, saturated at f_sat), 2 = voltage (inputs e1, e2 are coil voltages; coil currents are states)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="L" valueReference="13" description="Coil inductance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" min="0.000000001" start="0.0006"/>
    </ScalarVariable>
    <ScalarVariable name="R" valueReference="14" description="Coil resistance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="0.000001" start="6"/>
    </ScalarVariable>
    <ScalarVariable name="mu" valueReference="15" description="Force constant, also the back-EMF constant in V s/m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/A" min="0.000001" start="2.5"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat" valueReference="16" description="Saturation of each actuator force in force mode; 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="stepping" valueReference="17" description="Evaluation of the zero-order hold: modal form (fast) or dense (reference). Stepping: 1 = modal (real block-diagonal modal form, cost n (m + p) per step), 2 = dense (dense Ad, Bd (the reference), cost n (n + m + p) per step)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="a0" valueReference="18" description="Ground acceleration" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c1" valueReference="19" description="VIBISIO actuator force demand (force mode)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c2" valueReference="20" description="MPLAT actuator force demand (force mode)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_iut" valueReference="21" description="Force of the item under test on the MPLAT" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e1" valueReference="22" description="VIBISIO actuator coil voltage (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e2" valueReference="23" description="MPLAT actuator coil voltage (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="a1" valueReference="24" description="VIBISIO absolute acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a2" valueReference="25" description="MPLAT absolute acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="v1" valueReference="26" description="VIBISIO absolute velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v2" valueReference="27" description="MPLAT absolute velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="u1" valueReference="28" description="VIBISIO absolute displacement" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="u2" valueReference="29" description="MPLAT absolute displacement" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="d_mplat" valueReference="30" description="MPLAT displacement relative to the VIBISIO, u2 - u1 (what the interferometers see)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="f_act1" valueReference="31" description="Force actually applied by the VIBISIO actuator" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act2" valueReference="32" description="Force actually applied by the MPLAT actuator" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="i1" valueReference="33" description="VIBISIO coil current (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i2" valueReference="34" description="MPLAT coil current (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="u0" valueReference="35" description="Ground displacement" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v0" valueReference="36" description="Ground velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="a_base" valueReference="37" description="Ground acceleration as the plant sees it (the large mass lags a0 slightly)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="25" dependencies="19 20 21 22"/>
      <Unknown index="26" dependencies="19 20 21 22"/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies="20"/>
      <Unknown index="33" dependencies="21"/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies="19 20 21 22"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
