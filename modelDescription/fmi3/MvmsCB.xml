<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="MvmsCB" instantiationToken="{f8cf73c1-31fb-543a-9876-8b9fd5f5b542}" description="MVMS full Craig-Bampton plant (6 DoF, read from resources/mvms_cb.plant) with 12 voice-coil actuators and their coil dynamics, ground acceleration at the feet through the large-mass method, IUT force and moment at the top-plate centre; exact zero-order-hold stepping in modal form" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="MvmsCB" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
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
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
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
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Damping" description="Damping model of the structure">
      <Item name="rayleigh" value="2" description="C = alpha M + beta K of the structure"/>
      <Item name="modal" value="3" description="ratio xi on every mode of the plant with its large mass"/>
      <Item name="fixed_interface" value="4" description="ratio xi on the Craig-Bampton modal DoFs only, Damp_CB of [2.2]"/>
      <Item name="matrix" value="5" description="the damping matrix of the plant file (user plants)"/>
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
    <Enumeration name="damping" valueReference="0" description="Damping model: rayleigh (alpha, beta), modal (xi on every mode), fixed_interface (xi on the fixed-interface modal DoFs, [2.2]) or matrix (the plant file's)" causality="parameter" variability="fixed" initial="exact" declaredType="Damping" start="3"/>
    <Float64 name="rayleigh_alpha" valueReference="1" description="Rayleigh mass-proportional coefficient alpha [2.26] (model-validation value)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.31338"/>
    <Float64 name="rayleigh_beta" valueReference="2" description="Rayleigh stiffness-proportional coefficient beta [2.26] (model-validation value)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.000079379"/>
    <Float64 name="xi" valueReference="3" description="Damping ratio of every mode (modal) or of the fixed-interface modal DoFs (fixed_interface)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0.05"/>
    <Float64 name="mass_ratio" valueReference="4" description="Large mass at the feet over the structure's mass, in each direction" causality="parameter" variability="fixed" initial="exact" unit="1" min="1" max="1000000000" start="1000000"/>
    <Float64 name="k0" valueReference="5" description="Soft spring holding the large mass in each direction" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0.000001" start="1"/>
    <Enumeration name="actuators" valueReference="6" description="Actuator inputs: forces (f_c_*) or coil voltages (e_*)" causality="parameter" variability="fixed" initial="exact" declaredType="Actuators" start="2"/>
    <Float64 name="L" valueReference="7" description="Coil inductance of every actuator" causality="parameter" variability="fixed" initial="exact" unit="H" min="0.000000001" start="0.0006"/>
    <Float64 name="R" valueReference="8" description="Coil resistance of every actuator" causality="parameter" variability="fixed" initial="exact" unit="Ohm" min="0.000001" start="6"/>
    <Float64 name="mu" valueReference="9" description="Force constant of every actuator, also the back-EMF constant in V s/m" causality="parameter" variability="fixed" initial="exact" unit="N/A" min="0.000001" start="2.5"/>
    <Float64 name="f_sat" valueReference="10" description="Saturation of each actuator force in force mode; 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="3"/>
    <Enumeration name="stepping" valueReference="11" description="Evaluation of the zero-order hold: modal form (fast) or dense (reference)" causality="parameter" variability="fixed" initial="exact" declaredType="Stepping" start="1"/>
    <Float64 name="a0_x" valueReference="12" description="Ground acceleration at the feet along the axis the name ends with (drives the large masses)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="a0_y" valueReference="13" description="Ground acceleration at the feet along the axis the name ends with (drives the large masses)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="a0_z" valueReference="14" description="Ground acceleration at the feet along the axis the name ends with (drives the large masses)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="e_ACT_VB_L_-X-Y" valueReference="15" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_VB_H_-X-Y" valueReference="16" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_VB_L_-X+Y" valueReference="17" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_VB_H_-X+Y" valueReference="18" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_VB_L_+X" valueReference="19" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_VB_H_+X" valueReference="20" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_MP_L_+X" valueReference="21" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_MP_L_-X-Y" valueReference="22" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_MP_L_-X+Y" valueReference="23" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_MP_H_-X" valueReference="24" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_MP_H_+X-Y" valueReference="25" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="e_ACT_MP_H_+X+Y" valueReference="26" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="f_c_ACT_VB_L_-X-Y" valueReference="27" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_VB_H_-X-Y" valueReference="28" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_VB_L_-X+Y" valueReference="29" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_VB_H_-X+Y" valueReference="30" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_VB_L_+X" valueReference="31" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_VB_H_+X" valueReference="32" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_MP_L_+X" valueReference="33" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_MP_L_-X-Y" valueReference="34" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_MP_L_-X+Y" valueReference="35" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_MP_H_-X" valueReference="36" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_MP_H_+X-Y" valueReference="37" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_c_ACT_MP_H_+X+Y" valueReference="38" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_iut_x" valueReference="39" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_iut_y" valueReference="40" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_iut_z" valueReference="41" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="m_iut_x" valueReference="42" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="m_iut_y" valueReference="43" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="m_iut_z" valueReference="44" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="v_seismometer1_x" valueReference="45" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer1_y" valueReference="46" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer1_z" valueReference="47" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer2_x" valueReference="48" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer2_y" valueReference="49" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer2_z" valueReference="50" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer3_x" valueReference="51" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer3_y" valueReference="52" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer3_z" valueReference="53" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer4_x" valueReference="54" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer4_y" valueReference="55" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="v_seismometer4_z" valueReference="56" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="d_interferometer1" valueReference="57" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="d_interferometer2" valueReference="58" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="d_interferometer3" valueReference="59" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="d_interferometer4" valueReference="60" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="d_interferometer5" valueReference="61" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="d_interferometer6" valueReference="62" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="a_top_plate_x" valueReference="63" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="a_top_plate_y" valueReference="64" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="a_top_plate_z" valueReference="65" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="a_top_plate_rx" valueReference="66" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated" unit="rad/s2"/>
    <Float64 name="a_top_plate_ry" valueReference="67" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated" unit="rad/s2"/>
    <Float64 name="a_top_plate_rz" valueReference="68" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated" unit="rad/s2"/>
    <Float64 name="a_vibisio_x" valueReference="69" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="a_vibisio_y" valueReference="70" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="a_vibisio_z" valueReference="71" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="a_vibisio_rx" valueReference="72" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated" unit="rad/s2"/>
    <Float64 name="a_vibisio_ry" valueReference="73" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated" unit="rad/s2"/>
    <Float64 name="a_vibisio_rz" valueReference="74" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated" unit="rad/s2"/>
    <Float64 name="i_ACT_VB_L_-X-Y" valueReference="75" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_VB_H_-X-Y" valueReference="76" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_VB_L_-X+Y" valueReference="77" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_VB_H_-X+Y" valueReference="78" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_VB_L_+X" valueReference="79" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_VB_H_+X" valueReference="80" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_MP_L_+X" valueReference="81" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_MP_L_-X-Y" valueReference="82" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_MP_L_-X+Y" valueReference="83" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_MP_H_-X" valueReference="84" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_MP_H_+X-Y" valueReference="85" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="i_ACT_MP_H_+X+Y" valueReference="86" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="f_act_ACT_VB_L_-X-Y" valueReference="87" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_VB_H_-X-Y" valueReference="88" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_VB_L_-X+Y" valueReference="89" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_VB_H_-X+Y" valueReference="90" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_VB_L_+X" valueReference="91" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_VB_H_+X" valueReference="92" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_MP_L_+X" valueReference="93" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_MP_L_-X-Y" valueReference="94" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_MP_L_-X+Y" valueReference="95" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_MP_H_-X" valueReference="96" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_MP_H_+X-Y" valueReference="97" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_act_ACT_MP_H_+X+Y" valueReference="98" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="a_base_x" valueReference="99" description="Acceleration of the feet as the plant sees it (the large mass lags a0 slightly)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="a_base_y" valueReference="100" description="Acceleration of the feet as the plant sees it (the large mass lags a0 slightly)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="a_base_z" valueReference="101" description="Acceleration of the feet as the plant sees it (the large mass lags a0 slightly)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="time" valueReference="102" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="45" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <Output valueReference="47" dependencies=""/>
    <Output valueReference="48" dependencies=""/>
    <Output valueReference="49" dependencies=""/>
    <Output valueReference="50" dependencies=""/>
    <Output valueReference="51" dependencies=""/>
    <Output valueReference="52" dependencies=""/>
    <Output valueReference="53" dependencies=""/>
    <Output valueReference="54" dependencies=""/>
    <Output valueReference="55" dependencies=""/>
    <Output valueReference="56" dependencies=""/>
    <Output valueReference="57" dependencies=""/>
    <Output valueReference="58" dependencies=""/>
    <Output valueReference="59" dependencies=""/>
    <Output valueReference="60" dependencies=""/>
    <Output valueReference="61" dependencies=""/>
    <Output valueReference="62" dependencies=""/>
    <Output valueReference="63" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="64" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="65" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="66" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="67" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="68" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="69" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="70" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="71" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="72" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="73" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="74" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="75" dependencies=""/>
    <Output valueReference="76" dependencies=""/>
    <Output valueReference="77" dependencies=""/>
    <Output valueReference="78" dependencies=""/>
    <Output valueReference="79" dependencies=""/>
    <Output valueReference="80" dependencies=""/>
    <Output valueReference="81" dependencies=""/>
    <Output valueReference="82" dependencies=""/>
    <Output valueReference="83" dependencies=""/>
    <Output valueReference="84" dependencies=""/>
    <Output valueReference="85" dependencies=""/>
    <Output valueReference="86" dependencies=""/>
    <Output valueReference="87" dependencies="27"/>
    <Output valueReference="88" dependencies="28"/>
    <Output valueReference="89" dependencies="29"/>
    <Output valueReference="90" dependencies="30"/>
    <Output valueReference="91" dependencies="31"/>
    <Output valueReference="92" dependencies="32"/>
    <Output valueReference="93" dependencies="33"/>
    <Output valueReference="94" dependencies="34"/>
    <Output valueReference="95" dependencies="35"/>
    <Output valueReference="96" dependencies="36"/>
    <Output valueReference="97" dependencies="37"/>
    <Output valueReference="98" dependencies="38"/>
    <Output valueReference="99" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="100" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="101" dependencies="12 13 14 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
    <InitialUnknown valueReference="49"/>
    <InitialUnknown valueReference="50"/>
    <InitialUnknown valueReference="51"/>
    <InitialUnknown valueReference="52"/>
    <InitialUnknown valueReference="53"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="55"/>
    <InitialUnknown valueReference="56"/>
    <InitialUnknown valueReference="57"/>
    <InitialUnknown valueReference="58"/>
    <InitialUnknown valueReference="59"/>
    <InitialUnknown valueReference="60"/>
    <InitialUnknown valueReference="61"/>
    <InitialUnknown valueReference="62"/>
    <InitialUnknown valueReference="63"/>
    <InitialUnknown valueReference="64"/>
    <InitialUnknown valueReference="65"/>
    <InitialUnknown valueReference="66"/>
    <InitialUnknown valueReference="67"/>
    <InitialUnknown valueReference="68"/>
    <InitialUnknown valueReference="69"/>
    <InitialUnknown valueReference="70"/>
    <InitialUnknown valueReference="71"/>
    <InitialUnknown valueReference="72"/>
    <InitialUnknown valueReference="73"/>
    <InitialUnknown valueReference="74"/>
    <InitialUnknown valueReference="75"/>
    <InitialUnknown valueReference="76"/>
    <InitialUnknown valueReference="77"/>
    <InitialUnknown valueReference="78"/>
    <InitialUnknown valueReference="79"/>
    <InitialUnknown valueReference="80"/>
    <InitialUnknown valueReference="81"/>
    <InitialUnknown valueReference="82"/>
    <InitialUnknown valueReference="83"/>
    <InitialUnknown valueReference="84"/>
    <InitialUnknown valueReference="85"/>
    <InitialUnknown valueReference="86"/>
    <InitialUnknown valueReference="87"/>
    <InitialUnknown valueReference="88"/>
    <InitialUnknown valueReference="89"/>
    <InitialUnknown valueReference="90"/>
    <InitialUnknown valueReference="91"/>
    <InitialUnknown valueReference="92"/>
    <InitialUnknown valueReference="93"/>
    <InitialUnknown valueReference="94"/>
    <InitialUnknown valueReference="95"/>
    <InitialUnknown valueReference="96"/>
    <InitialUnknown valueReference="97"/>
    <InitialUnknown valueReference="98"/>
    <InitialUnknown valueReference="99"/>
    <InitialUnknown valueReference="100"/>
    <InitialUnknown valueReference="101"/>
  </ModelStructure>
</fmiModelDescription>
