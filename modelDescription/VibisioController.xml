<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="VibisioController" guid="{12542996-caf2-5e74-b0c5-4835f8ab82b2}" description="VIBISIO controller in six DoF: the seismometers' voltages to the VIBISIO's rigid velocities at the top-plate centre (least squares), a sky-hook -g H~(s) per DoF [3.41] plus an optional feedforward per translation from the ground seismometer [3.54], the wrench mapped to the six VIBISIO coil forces, each saturated at its own limit; geometry from resources/mvms_cb.geometry.json" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="VibisioController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialisation, resets, step-size changes"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal, with the reason"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="sensitivity" valueReference="0" description="Velocity sensitivity of the seismometers (volts per m/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0.000000001" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="g_x" valueReference="1" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0" start="824.83"/>
    </ScalarVariable>
    <ScalarVariable name="g_y" valueReference="2" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0" start="824.83"/>
    </ScalarVariable>
    <ScalarVariable name="g_z" valueReference="3" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0" start="824.83"/>
    </ScalarVariable>
    <ScalarVariable name="g_rx" valueReference="4" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="88.6"/>
    </ScalarVariable>
    <ScalarVariable name="g_ry" valueReference="5" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="88.53"/>
    </ScalarVariable>
    <ScalarVariable name="g_rz" valueReference="6" description="Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="76.13"/>
    </ScalarVariable>
    <ScalarVariable name="xi_x" valueReference="7" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.000001" start="0.707"/>
    </ScalarVariable>
    <ScalarVariable name="xi_y" valueReference="8" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.000001" start="0.707"/>
    </ScalarVariable>
    <ScalarVariable name="xi_z" valueReference="9" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.000001" start="0.707"/>
    </ScalarVariable>
    <ScalarVariable name="xi_rx" valueReference="10" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.000001" start="0.707"/>
    </ScalarVariable>
    <ScalarVariable name="xi_ry" valueReference="11" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.000001" start="0.707"/>
    </ScalarVariable>
    <ScalarVariable name="xi_rz" valueReference="12" description="Damping ratio of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.000001" start="0.707"/>
    </ScalarVariable>
    <ScalarVariable name="f_int_x" valueReference="13" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="f_int_y" valueReference="14" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="f_int_z" valueReference="15" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="f_int_rx" valueReference="16" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="f_int_ry" valueReference="17" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="f_int_rz" valueReference="18" description="Corner frequency of the DoF's pseudo-integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.000001" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="feedforward" valueReference="19" description="Add the disturbance feedforward of each translation from the ground seismometer (seismometer 4)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_x" valueReference="20" description="Leak of the feedforward's two integrators in this translation [3.54]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.000001" start="1.3131857292005336"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_y" valueReference="21" description="Leak of the feedforward's two integrators in this translation [3.54]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.000001" start="1.3131857292005336"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_z" valueReference="22" description="Leak of the feedforward's two integrators in this translation [3.54]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.000001" start="1.3131857292005336"/>
    </ScalarVariable>
    <ScalarVariable name="c_hat_x" valueReference="23" description="Estimate of the VIBISIO isolator's damping in this translation (the study's c1 vertically, the same damping ratio laterally; c_hat = k_hat = 0 switches the translation's feedforward off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="149.63"/>
    </ScalarVariable>
    <ScalarVariable name="c_hat_y" valueReference="24" description="Estimate of the VIBISIO isolator's damping in this translation (the study's c1 vertically, the same damping ratio laterally; c_hat = k_hat = 0 switches the translation's feedforward off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="149.63"/>
    </ScalarVariable>
    <ScalarVariable name="c_hat_z" valueReference="25" description="Estimate of the VIBISIO isolator's damping in this translation (the study's c1 vertically, the same damping ratio laterally; c_hat = k_hat = 0 switches the translation's feedforward off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="92.3824"/>
    </ScalarVariable>
    <ScalarVariable name="k_hat_x" valueReference="26" description="Estimate of the VIBISIO isolator's stiffness in this translation (the study's k1 vertically, the reference isolator's laterally)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="6562.09"/>
    </ScalarVariable>
    <ScalarVariable name="k_hat_y" valueReference="27" description="Estimate of the VIBISIO isolator's stiffness in this translation (the study's k1 vertically, the reference isolator's laterally)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="6562.09"/>
    </ScalarVariable>
    <ScalarVariable name="k_hat_z" valueReference="28" description="Estimate of the VIBISIO isolator's stiffness in this translation (the study's k1 vertically, the reference isolator's laterally)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="2500"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_VB_L_-X-Y" valueReference="29" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_VB_H_-X-Y" valueReference="30" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_VB_L_-X+Y" valueReference="31" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_VB_H_-X+Y" valueReference="32" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_VB_L_+X" valueReference="33" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="f_sat_ACT_VB_H_+X" valueReference="34" description="Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer1_x" valueReference="35" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer1_y" valueReference="36" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer1_z" valueReference="37" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer2_x" valueReference="38" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer2_y" valueReference="39" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer2_z" valueReference="40" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer3_x" valueReference="41" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer3_y" valueReference="42" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer3_z" valueReference="43" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer4_x" valueReference="44" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer4_y" valueReference="45" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="volt_seismometer4_z" valueReference="46" description="Seismometer channel voltage (SeismometerArray)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_L_-X-Y" valueReference="47" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_H_-X-Y" valueReference="48" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_L_-X+Y" valueReference="49" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_H_-X+Y" valueReference="50" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_L_+X" valueReference="51" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_c_ACT_VB_H_+X" valueReference="52" description="Force command of the VIBISIO actuator, saturated at its limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_x" valueReference="53" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_y" valueReference="54" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_z" valueReference="55" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="m_x" valueReference="56" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="m_y" valueReference="57" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="m_z" valueReference="58" description="Wrench demanded of the VIBISIO at the top-plate centre, before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="saturated" valueReference="59" description="Whether any actuator's demand exceeds its limit" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="48" dependencies="36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="49" dependencies="36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="50" dependencies="36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="51" dependencies="36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="52" dependencies="36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="53" dependencies="36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="54" dependencies="36 37 38 39 40 41 42 43 44 45"/>
      <Unknown index="55" dependencies="36 37 38 39 40 41 42 43 44 46"/>
      <Unknown index="56" dependencies="36 37 38 39 40 41 42 43 44 47"/>
      <Unknown index="57" dependencies="36 37 38 39 40 41 42 43 44"/>
      <Unknown index="58" dependencies="36 37 38 39 40 41 42 43 44"/>
      <Unknown index="59" dependencies="36 37 38 39 40 41 42 43 44"/>
      <Unknown index="60" dependencies="36 37 38 39 40 41 42 43 44 45 46 47"/>
    </Outputs>
    <InitialUnknowns>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
