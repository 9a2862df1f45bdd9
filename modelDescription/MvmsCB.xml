<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MvmsCB" guid="{f8cf73c1-31fb-543a-9876-8b9fd5f5b542}" description="MVMS full Craig-Bampton plant (6 DoF, read from resources/mvms_cb.plant) with 12 voice-coil actuators and their coil dynamics, ground acceleration at the feet through the large-mass method, IUT force and moment at the top-plate centre; exact zero-order-hold stepping in modal form" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="MvmsCB" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialisation, resets, step-size changes"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal, with the reason"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="damping" valueReference="0" description="Damping model: rayleigh (alpha, beta), modal (xi on every mode), fixed_interface (xi on the fixed-interface modal DoFs, [2.2]) or matrix (the plant file's). Damping: 2 = rayleigh (C = alpha M + beta K of the structure), 3 = modal (ratio xi on every mode of the plant with its large mass), 4 = fixed_interface (ratio xi on the Craig-Bampton modal DoFs only, Damp_CB of [2.2]), 5 = matrix (the damping matrix of the plant file (user plants))" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="5" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="rayleigh_alpha" valueReference="1" description="Rayleigh mass-proportional coefficient alpha [2.26] (model-validation value)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="0.31338"/>
    </ScalarVariable>
    <ScalarVariable name="rayleigh_beta" valueReference="2" description="Rayleigh stiffness-proportional coefficient beta [2.26] (model-validation value)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.000079379"/>
    </ScalarVariable>
    <ScalarVariable name="xi" valueReference="3" description="Damping ratio of every mode (modal) or of the fixed-interface modal DoFs (fixed_interface)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="mass_ratio" valueReference="4" description="Large mass at the feet over the structure's mass, in each direction" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1" max="1000000000" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="k0" valueReference="5" description="Soft spring holding the large mass in each direction" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.000001" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="actuators" valueReference="6" description="Actuator inputs: forces (f_c_*) or coil voltages (e_*). Actuators: 1 = force (inputs f_c1, f_c2 are forces, saturated at f_sat), 2 = voltage (inputs e1, e2 are coil voltages; coil currents are states)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="L" valueReference="7" description="Coil inductance of every actuator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" min="0.000000001" start="0.0006"/>
    </ScalarVariable>
    <ScalarVariable name="R" valueReference="8" description="Coil resistance of every actuator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="0.000001" start="6"/>
    </ScalarVariable>
    <ScalarVariable name="mu" valueReference="9" description="Force constant of every actuator, also the back-EMF constant in V s/m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/A" min="0.000001" start="2.5"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat" valueReference="10" description="Saturation of each actuator force in force mode; 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="stepping" valueReference="11" description="Evaluation of the zero-order hold: modal form (fast) or dense (reference). Stepping: 1 = modal (real block-diagonal modal form, cost n (m + p) per step), 2 = dense (dense Ad, Bd (the reference), cost n (n + m + p) per step)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="a0_x" valueReference="12" description="Ground acceleration at the feet along the axis the name ends with (drives the large masses)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="a0_y" valueReference="13" description="Ground acceleration at the feet along the axis the name ends with (drives the large masses)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="a0_z" valueReference="14" description="Ground acceleration at the feet along the axis the name ends with (drives the large masses)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_VB_L_-X-Y" valueReference="15" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_VB_H_-X-Y" valueReference="16" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_VB_L_-X+Y" valueReference="17" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_VB_H_-X+Y" valueReference="18" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_VB_L_+X" valueReference="19" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_VB_H_+X" valueReference="20" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_MP_L_+X" valueReference="21" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_MP_L_-X-Y" valueReference="22" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_MP_L_-X+Y" valueReference="23" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_MP_H_-X" valueReference="24" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_MP_H_+X-Y" valueReference="25" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_ACT_MP_H_+X+Y" valueReference="26" description="Coil voltage of the actuator the name carries (voltage mode)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_L_-X-Y" valueReference="27" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_H_-X-Y" valueReference="28" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_L_-X+Y" valueReference="29" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_H_-X+Y" valueReference="30" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_L_+X" valueReference="31" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_H_+X" valueReference="32" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_L_+X" valueReference="33" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_L_-X-Y" valueReference="34" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_L_-X+Y" valueReference="35" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_H_-X" valueReference="36" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_H_+X-Y" valueReference="37" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_MP_H_+X+Y" valueReference="38" description="Force demand of the actuator the name carries (force mode), + pushes the coil along its axis" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_iut_x" valueReference="39" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_iut_y" valueReference="40" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_iut_z" valueReference="41" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="m_iut_x" valueReference="42" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="m_iut_y" valueReference="43" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="m_iut_z" valueReference="44" description="Force or moment of the item under test at the top-plate centre" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer1_x" valueReference="45" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer1_y" valueReference="46" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer1_z" valueReference="47" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer2_x" valueReference="48" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer2_y" valueReference="49" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer2_z" valueReference="50" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer3_x" valueReference="51" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer3_y" valueReference="52" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer3_z" valueReference="53" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer4_x" valueReference="54" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer4_y" valueReference="55" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_seismometer4_z" valueReference="56" description="Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="d_interferometer1" valueReference="57" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="d_interferometer2" valueReference="58" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="d_interferometer3" valueReference="59" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="d_interferometer4" valueReference="60" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="d_interferometer5" valueReference="61" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="d_interferometer6" valueReference="62" description="Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="a_top_plate_x" valueReference="63" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_top_plate_y" valueReference="64" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_top_plate_z" valueReference="65" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_top_plate_rx" valueReference="66" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_top_plate_ry" valueReference="67" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_top_plate_rz" valueReference="68" description="Absolute acceleration of the top-plate (MPLAT) centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_vibisio_x" valueReference="69" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_vibisio_y" valueReference="70" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_vibisio_z" valueReference="71" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_vibisio_rx" valueReference="72" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_vibisio_ry" valueReference="73" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_vibisio_rz" valueReference="74" description="Absolute acceleration of the VIBISIO top-plate centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_VB_L_-X-Y" valueReference="75" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_VB_H_-X-Y" valueReference="76" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_VB_L_-X+Y" valueReference="77" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_VB_H_-X+Y" valueReference="78" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_VB_L_+X" valueReference="79" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_VB_H_+X" valueReference="80" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_MP_L_+X" valueReference="81" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_MP_L_-X-Y" valueReference="82" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_MP_L_-X+Y" valueReference="83" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_MP_H_-X" valueReference="84" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_MP_H_+X-Y" valueReference="85" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="i_ACT_MP_H_+X+Y" valueReference="86" description="Coil current of the actuator (voltage mode; 0 in force mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_VB_L_-X-Y" valueReference="87" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_VB_H_-X-Y" valueReference="88" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_VB_L_-X+Y" valueReference="89" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_VB_H_-X+Y" valueReference="90" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_VB_L_+X" valueReference="91" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_VB_H_+X" valueReference="92" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_MP_L_+X" valueReference="93" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_MP_L_-X-Y" valueReference="94" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_MP_L_-X+Y" valueReference="95" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_MP_H_-X" valueReference="96" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_MP_H_+X-Y" valueReference="97" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_act_ACT_MP_H_+X+Y" valueReference="98" description="Force the actuator applies" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="a_base_x" valueReference="99" description="Acceleration of the feet as the plant sees it (the large mass lags a0 slightly)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_base_y" valueReference="100" description="Acceleration of the feet as the plant sees it (the large mass lags a0 slightly)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_base_z" valueReference="101" description="Acceleration of the feet as the plant sees it (the large mass lags a0 slightly)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="65" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="66" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="67" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="68" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="69" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="70" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="71" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="72" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="73" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="74" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="75" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies="28"/>
      <Unknown index="89" dependencies="29"/>
      <Unknown index="90" dependencies="30"/>
      <Unknown index="91" dependencies="31"/>
      <Unknown index="92" dependencies="32"/>
      <Unknown index="93" dependencies="33"/>
      <Unknown index="94" dependencies="34"/>
      <Unknown index="95" dependencies="35"/>
      <Unknown index="96" dependencies="36"/>
      <Unknown index="97" dependencies="37"/>
      <Unknown index="98" dependencies="38"/>
      <Unknown index="99" dependencies="39"/>
      <Unknown index="100" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="101" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="102" dependencies="13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
