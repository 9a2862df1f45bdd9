<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HinfController" guid="{09a44cc4-73de-5aed-a6ce-163fb12a2023}" description="MPLAT controller f_c = sat(K(s) d_meas), K read from resources/hinf_controller.json (state space or transfer function; replace the file, or run `mvms hinf --fmu`, to use another design). The shipped K is the project's H-infinity design for Mvms2Dof in sensor mode (`mvms hinf` with its default weights); design = 2 takes resources/hinf_controller_condensed_cb.json instead, the project's design for MvmsCondensedCB" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="HinfController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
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
    <ScalarVariable name="f_sat" valueReference="0" description="Saturation of the force command; 0 disables it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="d_meas" valueReference="1" description="Measured MPLAT displacement" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_c" valueReference="2" description="MPLAT actuator force command, saturated" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_demand" valueReference="3" description="Force demanded before the saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="saturated" valueReference="4" description="Whether the demand exceeds the saturation" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="design" valueReference="5" description="Which controller file: 1 resources/hinf_controller.json (the design for Mvms2Dof, or what `mvms hinf --fmu` put there), 2 resources/hinf_controller_condensed_cb.json (the project's design for MvmsCondensedCB)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
