<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MplatController" guid="{b5591699-05f7-5d0d-a215-7f930b66a782}" description="MPLAT controller in six DoF: the six interferometers to the MPLAT's motions relative to the VIBISIO at the top-plate centre, an H-infinity design per DoF (resources/hinf_mplat_&lt;axis&gt;.json, `mvms hinf` on the axis's 2DoF equivalent) as an acceleration command, the MPLAT's mass matrix, the six MPLAT coil forces each saturated at its own limit; and the IUT wrench measured: the geometry's wrench estimate fitted on the plant, a constant combination of the four seismometers' motions, the interferometers' and both sets of coil forces (or the rigid-body estimate, the MPLAT's mass matrix times its acceleration minus the coils' wrench); geometry from resources/mvms_cb.geometry.json" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="MplatController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialisation, resets, step-size changes"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal, with the reason"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="design_mass" valueReference="0" description="The MPLAT mass the per-axis designs are normalised to: a design's force over it is the axis's acceleration command" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.000000001" start="67.1"/>
    </ScalarVariable>
    <ScalarVariable name="sensitivity" valueReference="1" description="Velocity sensitivity of the seismometers (volts per m/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0.000000001" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="f_low" valueReference="2" description="Lower corner of the seismometers' band-pass, which the estimate undoes" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" max="1" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="f_high" valueReference="3" description="Upper corner of the seismometers' band-pass, which the estimate undoes" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="2" max="100000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="f_estimate" valueReference="4" description="Corner of the four-pole low-pass behind the estimate's differentiations (its phase at f is 4 atan(f / f_estimate)); keep 2 pi f_estimate h below about 0.3 for a communication step h" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" start="500"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_MP_L_+X" valueReference="5" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_MP_L_-X-Y" valueReference="6" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_MP_L_-X+Y" valueReference="7" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_MP_H_-X" valueReference="8" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_MP_H_+X-Y" valueReference="9" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_MP_H_+X+Y" valueReference="10" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="d_meas1" valueReference="11" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_meas2" valueReference="12" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_meas3" valueReference="13" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_meas4" valueReference="14" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_meas5" valueReference="15" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_meas6" valueReference="16" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer1_x" valueReference="17" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer1_y" valueReference="18" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer1_z" valueReference="19" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer2_x" valueReference="20" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer2_y" valueReference="21" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer2_z" valueReference="22" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer3_x" valueReference="23" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer3_y" valueReference="24" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer3_z" valueReference="25" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_L_+X" valueReference="26" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_L_-X-Y" valueReference="27" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_L_-X+Y" valueReference="28" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_H_-X" valueReference="29" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_H_+X-Y" valueReference="30" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_H_+X+Y" valueReference="31" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_x" valueReference="32" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_y" valueReference="33" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_z" valueReference="34" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="m_x" valueReference="35" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="m_y" valueReference="36" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="m_z" valueReference="37" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="f_iut_est_x" valueReference="38" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_iut_est_y" valueReference="39" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_iut_est_z" valueReference="40" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="m_iut_est_x" valueReference="41" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="m_iut_est_y" valueReference="42" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="m_iut_est_z" valueReference="43" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="saturated" valueReference="44" description="Whether any actuator's demand exceeds its limit" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer4_x" valueReference="45" description="Seismometer channel voltage (SeismometerArray); the fitted estimate reads it" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer4_y" valueReference="46" description="Seismometer channel voltage (SeismometerArray); the fitted estimate reads it" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer4_z" valueReference="47" description="Seismometer channel voltage (SeismometerArray); the fitted estimate reads it" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_L_-X-Y" valueReference="48" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_H_-X-Y" valueReference="49" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_L_-X+Y" valueReference="50" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_H_-X+Y" valueReference="51" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_L_+X" valueReference="52" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_H_+X" valueReference="53" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_velocity" valueReference="54" description="Corner of the high-pass that the seismometers' velocity estimate keeps in place of the band-pass's lower corner (docs/models.md 4.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" max="1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="rigid_estimate" valueReference="55" description="Measure the IUT wrench with the rigid-body estimate (docs/models.md 4.2) rather than the geometry's fitted one; a geometry without a fitted one always uses it" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
