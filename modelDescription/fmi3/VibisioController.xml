<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="VibisioController" instantiationToken="{12542996-caf2-5e74-b0c5-4835f8ab82b2}" description="VIBISIO controller in six DoF: the seismometers' voltages to the VIBISIO's rigid velocities at the top-plate centre (least squares), a sky-hook -g H~(s) per DoF [3.41] plus an optional feedforward per translation from the ground seismometer [3.54], the wrench mapped to the six VIBISIO coil forces, each saturated at its own limit; geometry from resources/mvms_cb.geometry.json" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="VibisioController" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="V.s/m">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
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
    <Float64 name="sensitivity" valueReference="0" description="Velocity sensitivity of the seismometers (volts per m/s)" causality="parameter" variability="fixed" initial="exact" unit="V.s/m" min="0.000000001" start="2000"/>
    <Float64 name="g_x" valueReference="1" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0" start="824.83"/>
    <Float64 name="g_y" valueReference="2" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0" start="824.83"/>
    <Float64 name="g_z" valueReference="3" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0" start="824.83"/>
    <Float64 name="g_rx" valueReference="4" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact" unit="N.m.s/rad" min="0" start="88.6"/>
    <Float64 name="g_ry" valueReference="5" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact" unit="N.m.s/rad" min="0" start="88.53"/>
    <Float64 name="g_rz" valueReference="6" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact" unit="N.m.s/rad" min="0" start="76.13"/>
    <Float64 name="xi_x" valueReference="7" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.000001" start="0.707"/>
    <Float64 name="xi_y" valueReference="8" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.000001" start="0.707"/>
    <Float64 name="xi_z" valueReference="9" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.000001" start="0.707"/>
    <Float64 name="xi_rx" valueReference="10" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.000001" start="0.707"/>
    <Float64 name="xi_ry" valueReference="11" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.000001" start="0.707"/>
    <Float64 name="xi_rz" valueReference="12" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.000001" start="0.707"/>
    <Float64 name="f_int_x" valueReference="13" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.01"/>
    <Float64 name="f_int_y" valueReference="14" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.01"/>
    <Float64 name="f_int_z" valueReference="15" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.01"/>
    <Float64 name="f_int_rx" valueReference="16" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.01"/>
    <Float64 name="f_int_ry" valueReference="17" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.01"/>
    <Float64 name="f_int_rz" valueReference="18" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" start="0.01"/>
    <Boolean name="feedforward" valueReference="19" description="Add the disturbance feedforward of each translation from the ground seismometer (seismometer 4)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="alpha_x" valueReference="20" description="Leak of the feedforward's two integrators in this translation [3.54]" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0.000001" start="1.3131857292005336"/>
    <Float64 name="alpha_y" valueReference="21" description="Leak of the feedforward's two integrators in this translation [3.54]" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0.000001" start="1.3131857292005336"/>
    <Float64 name="alpha_z" valueReference="22" description="Leak of the feedforward's two integrators in this translation [3.54]" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0.000001" start="1.3131857292005336"/>
    <Float64 name="c_hat_x" valueReference="23" description="Estimate of the VIBISIO isolator's damping in this translation (the study's c1 vertically, the same damping ratio laterally; c_hat = k_hat = 0 switches the translation's feedforward off)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="149.63"/>
    <Float64 name="c_hat_y" valueReference="24" description="Estimate of the VIBISIO isolator's damping in this translation (the study's c1 vertically, the same damping ratio laterally; c_hat = k_hat = 0 switches the translation's feedforward off)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="149.63"/>
    <Float64 name="c_hat_z" valueReference="25" description="Estimate of the VIBISIO isolator's damping in this translation (the study's c1 vertically, the same damping ratio laterally; c_hat = k_hat = 0 switches the translation's feedforward off)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="92.3824"/>
    <Float64 name="k_hat_x" valueReference="26" description="Estimate of the VIBISIO isolator's stiffness in this translation (the study's k1 vertically, the reference isolator's laterally)" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0" start="6562.09"/>
    <Float64 name="k_hat_y" valueReference="27" description="Estimate of the VIBISIO isolator's stiffness in this translation (the study's k1 vertically, the reference isolator's laterally)" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0" start="6562.09"/>
    <Float64 name="k_hat_z" valueReference="28" description="Estimate of the VIBISIO isolator's stiffness in this translation (the study's k1 vertically, the reference isolator's laterally)" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0" start="2500"/>
    <Float64 name="f_sat_ACT_VB_L_-X-Y" valueReference="29" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="1"/>
    <Float64 name="f_sat_ACT_VB_H_-X-Y" valueReference="30" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="1"/>
    <Float64 name="f_sat_ACT_VB_L_-X+Y" valueReference="31" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="1"/>
    <Float64 name="f_sat_ACT_VB_H_-X+Y" valueReference="32" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="1"/>
    <Float64 name="f_sat_ACT_VB_L_+X" valueReference="33" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="1"/>
    <Float64 name="f_sat_ACT_VB_H_+X" valueReference="34" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact" unit="N" min="0" start="1"/>
    <Float64 name="volt_seismometer1_x" valueReference="35" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer1_y" valueReference="36" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer1_z" valueReference="37" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer2_x" valueReference="38" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer2_y" valueReference="39" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer2_z" valueReference="40" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer3_x" valueReference="41" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer3_y" valueReference="42" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer3_z" valueReference="43" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer4_x" valueReference="44" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer4_y" valueReference="45" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="volt_seismometer4_z" valueReference="46" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="f_c_ACT_VB_L_-X-Y" valueReference="47" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_c_ACT_VB_H_-X-Y" valueReference="48" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_c_ACT_VB_L_-X+Y" valueReference="49" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_c_ACT_VB_H_-X+Y" valueReference="50" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_c_ACT_VB_L_+X" valueReference="51" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_c_ACT_VB_H_+X" valueReference="52" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_x" valueReference="53" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_y" valueReference="54" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_z" valueReference="55" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="m_x" valueReference="56" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="m_y" valueReference="57" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="m_z" valueReference="58" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Boolean name="saturated" valueReference="59" description="Whether any actuator's demand exceeds its limit" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="time" valueReference="60" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="47" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
    <Output valueReference="48" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
    <Output valueReference="49" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
    <Output valueReference="50" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
    <Output valueReference="51" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
    <Output valueReference="52" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
    <Output valueReference="53" dependencies="35 36 37 38 39 40 41 42 43 44"/>
    <Output valueReference="54" dependencies="35 36 37 38 39 40 41 42 43 45"/>
    <Output valueReference="55" dependencies="35 36 37 38 39 40 41 42 43 46"/>
    <Output valueReference="56" dependencies="35 36 37 38 39 40 41 42 43"/>
    <Output valueReference="57" dependencies="35 36 37 38 39 40 41 42 43"/>
    <Output valueReference="58" dependencies="35 36 37 38 39 40 41 42 43"/>
    <Output valueReference="59" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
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
  </ModelStructure>
</fmiModelDescription>
