<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="SeismometerArray" instantiationToken="{7264ee65-2879-55af-a961-d519042851c5}" description="The four tri-axial seismometers (Guralp CMG-3T) of MvmsCB as twelve channels: volt = sensitivity H(s) v with the band-pass H(s) = s/(s+a) b/(s+b), a = 2 pi f_low, b = 2 pi f_high [3.38], on each absolute velocity" generationTool="mvms-fmu 0.1.0" version="0.1.0" license="Apache-2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="SeismometerArray" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="V.s/m">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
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
    <Float64 name="f_low" valueReference="0" description="Lower corner frequency of every channel's band-pass (below f_high)" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0.000001" max="1" start="0.01"/>
    <Float64 name="f_high" valueReference="1" description="Upper corner frequency of every channel's band-pass (above f_low)" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="2" max="100000" start="100"/>
    <Float64 name="sensitivity" valueReference="2" description="Velocity sensitivity of every channel" causality="parameter" variability="tunable" initial="exact" unit="V.s/m" start="2000"/>
    <Float64 name="v_seismometer1_x" valueReference="3" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer1_y" valueReference="4" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer1_z" valueReference="5" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer2_x" valueReference="6" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer2_y" valueReference="7" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer2_z" valueReference="8" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer3_x" valueReference="9" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer3_y" valueReference="10" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer3_z" valueReference="11" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer4_x" valueReference="12" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer4_y" valueReference="13" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="v_seismometer4_z" valueReference="14" description="Absolute velocity at the seismometer along the axis the name ends with" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="volt_seismometer1_x" valueReference="15" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer1_y" valueReference="16" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer1_z" valueReference="17" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer2_x" valueReference="18" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer2_y" valueReference="19" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer2_z" valueReference="20" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer3_x" valueReference="21" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer3_y" valueReference="22" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer3_z" valueReference="23" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer4_x" valueReference="24" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer4_y" valueReference="25" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="volt_seismometer4_z" valueReference="26" description="Output voltage of the channel: sensitivity times the band-passed velocity" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="time" valueReference="27" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
  </ModelStructure>
</fmiModelDescription>
