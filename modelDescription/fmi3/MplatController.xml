<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="MplatController" instantiationToken="{b5591699-05f7-5d0d-a215-7f930b66a782}" description="MPLAT controller in six DoF: the six interferometers to the MPLAT's motions relative to the VIBISIO at the top-plate centre, an H-infinity design per DoF (resources/hinf_mplat_&lt;axis&gt;.json, `mvms hinf` on the axis's 2DoF equivalent) as an acceleration command, the MPLAT's mass matrix, the six MPLAT coil forces each saturated at its own limit; and the IUT wrench measured: the geometry's wrench estimate fitted on the plant, a constant combination of the four seismometers' motions, the interferometers' and both sets of coil forces (or the rigid-body estimate, the MPLAT's mass matrix times its acceleration minus the coils' wrench); geometry from resources/mvms_cb.geometry.json" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="MplatController" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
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
    <Float64 name="design_mass" valueReference="0" description="The MPLAT mass the per-axis designs are normalised to: a design's force over it is the axis's acceleration command" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.000000001" start="67.1"/>
    <Float64 name="sensitivity" valueReference="1" description="Velocity sensitivity of the seismometers (volts per m/s)" causality="parameter" variability="fixed" initial="exact" unit="V.s/m" min="0.000000001" start="2000"/>
    <Float64 name="f_low" valueReference="2" description="Lower corner of the seismometers' band-pass, which the estimate undoes" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" max="1" start="0.01"/>
    <Float64 name="f_high" valueReference="3" description="Upper corner of the seismometers' band-pass, which the estimate undoes" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="2" max="100000" start="100"/>
    <Float64 name="f_estimate" valueReference="4" description="Corner of the four-pole low-pass behind the estimate's differentiations (its phase at f is 4 atan(f / f_estimate)); keep 2 pi f_estimate h below about 0.3 for a communication step h" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="500"/>
    <Float64 name="f_sat_ACT_MP_L_+X" valueReference="5" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Float64 name="f_sat_ACT_MP_L_-X-Y" valueReference="6" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Float64 name="f_sat_ACT_MP_L_-X+Y" valueReference="7" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Float64 name="f_sat_ACT_MP_H_-X" valueReference="8" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Float64 name="f_sat_ACT_MP_H_+X-Y" valueReference="9" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Float64 name="f_sat_ACT_MP_H_+X+Y" valueReference="10" description="Saturation of this actuator's force; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Float64 name="d_meas1" valueReference="11" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="d_meas2" valueReference="12" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="d_meas3" valueReference="13" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="d_meas4" valueReference="14" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="d_meas5" valueReference="15" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="d_meas6" valueReference="16" description="Measured displacement of this interferometer (Interferometer)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="volt_seismometer1_x" valueReference="17" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer1_y" valueReference="18" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer1_z" valueReference="19" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer2_x" valueReference="20" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer2_y" valueReference="21" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer2_z" valueReference="22" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer3_x" valueReference="23" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer3_y" valueReference="24" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer3_z" valueReference="25" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="f_c_ACT_MP_L_+X" valueReference="26" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_c_ACT_MP_L_-X-Y" valueReference="27" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_c_ACT_MP_L_-X+Y" valueReference="28" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_c_ACT_MP_H_-X" valueReference="29" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_c_ACT_MP_H_+X-Y" valueReference="30" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_c_ACT_MP_H_+X+Y" valueReference="31" description="Force command of the MPLAT actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_x" valueReference="32" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_y" valueReference="33" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_z" valueReference="34" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="m_x" valueReference="35" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="m_y" valueReference="36" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="m_z" valueReference="37" description="Wrench demanded of the MPLAT at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="f_iut_est_x" valueReference="38" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_iut_est_y" valueReference="39" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_iut_est_z" valueReference="40" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="m_iut_est_x" valueReference="41" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="m_iut_est_y" valueReference="42" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="m_iut_est_z" valueReference="43" description="IUT wrench measured at the top-plate centre (docs/models.md 4.3)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Boolean name="saturated" valueReference="44" description="Whether any actuator's demand exceeds its limit" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="volt_seismometer4_x" valueReference="45" description="Seismometer channel voltage (SeismometerArray); the fitted estimate reads it" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer4_y" valueReference="46" description="Seismometer channel voltage (SeismometerArray); the fitted estimate reads it" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer4_z" valueReference="47" description="Seismometer channel voltage (SeismometerArray); the fitted estimate reads it" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="f_c_ACT_VB_L_-X-Y" valueReference="48" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_VB_H_-X-Y" valueReference="49" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_VB_L_-X+Y" valueReference="50" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_VB_H_-X+Y" valueReference="51" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_VB_L_+X" valueReference="52" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_VB_H_+X" valueReference="53" description="Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_velocity" valueReference="54" description="Corner of the high-pass that the seismometers' velocity estimate keeps in place of the band-pass's lower corner (docs/models.md 4.3)" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" max="1" start="0.001"/>
    <Boolean name="rigid_estimate" valueReference="55" description="Measure the IUT wrench with the rigid-body estimate (docs/models.md 4.2) rather than the geometry's fitted one; a geometry without a fitted one always uses it" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="time" valueReference="56" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="43" dependencies=""/>
    <Output valueReference="44" dependencies=""/>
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
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
  </ModelStructure>
</fmiModelDescription>
