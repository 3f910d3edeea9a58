<?xml version="1.0" encoding="UTF-8"?>
<!-- The WindC FMU: fmi2_wind.c (FMI 2) on the model in wind_model.c; the value references and the guid are shared
     with them. The variables are those of the pythonfmu Wind. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="WindC"
  guid="{c523b25f-c4de-4d37-8281-733759de1060}"
  description="Wind of Section 3.4 in C, the twin of Wind: von Karman or Dryden turbulence (MIL-F-8785C) with numpy's random stream, mean wind, 1-cosine gust"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="WindC"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="false"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="wind_model.c"/>
      <File name="fmi2_wind.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused parameters, values and calls"/>
    <Category name="logStatusWarning" description="warnings: a run too short for the turbulence statistics, a height above the low-altitude region"/>
    <Category name="logAll" description="the turbulence scales in use (with logging on)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <VendorAnnotations>
    <Tool name="quadrotor-cosim">
      <ParameterChecks>
        <String variable="model" allowed="von_karman dryden discrete_gust none"/>
        <String variable="gust_shape" allowed="rise_hold pulse"/>
        <ExclusiveMin variable="V"/>
        <ExclusiveMin variable="span"/>
        <ExclusiveMin variable="gust_duration"/>
      </ParameterChecks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="model" valueReference="0" description="von_karman | dryden | discrete_gust | none" causality="parameter" variability="fixed" initial="exact">
      <String start="von_karman"/>
    </ScalarVariable>
    <ScalarVariable name="W20" valueReference="1" description="wind speed at 20 ft [m/s] (Table 3.2); sigma_w = 0.1 W20" causality="parameter" variability="fixed" initial="exact">
      <Real start="3" unit="m/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="V" valueReference="2" description="airspeed V of the filters [m/s] (Table 3.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" unit="m/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="height" valueReference="3" description="height for L and sigma [m], magnitude used (Table 3.2: L_w = 1.2 m)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.2" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="L_u" valueReference="4" description="scale length of u [m]; 0 = from height (MIL-F-8785C)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L_v" valueReference="5" description="scale length of v [m]; 0 = from height" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L_w" valueReference="6" description="scale length of w [m]; 0 = height" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_u" valueReference="7" description="intensity of u [m/s]; 0 = from height and W20" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_v" valueReference="8" description="intensity of v [m/s]; 0 = from height and W20" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_w" valueReference="9" description="intensity of w [m/s]; 0 = 0.1 W20" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="normalize_variance" valueReference="10" description="scale the von Karman filters to variance sigma^2 exactly" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="heading" valueReference="11" description="direction of u (mean wind) from n1 toward n2 [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mean_wind[1]" valueReference="12" description="mean wind in N [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="mean_wind[2]" valueReference="13" description="mean wind in N [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="mean_wind[3]" valueReference="14" description="mean wind in N [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="span" valueReference="15" description="span b of the angular-rate forms [m] (rotor span 2 l)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_amplitude[1]" valueReference="16" description="discrete gust amplitude along u, v, w [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="gust_amplitude[2]" valueReference="17" description="discrete gust amplitude along u, v, w [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="gust_amplitude[3]" valueReference="18" description="discrete gust amplitude along u, v, w [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="gust_start" valueReference="19" description="discrete gust start time [s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="gust_duration" valueReference="20" description="discrete gust rise (rise_hold) or whole (pulse) time [s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_shape" valueReference="21" description="rise_hold (MIL-F-8785C) | pulse (rise and fall)" causality="parameter" variability="fixed" initial="exact">
      <String start="rise_hold"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="22" description="seed of the white noise (set per component by the master)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_velocity[1]" valueReference="23" description="air velocity in N incl. mean wind [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="gust_velocity[2]" valueReference="24" description="air velocity in N incl. mean wind [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="gust_velocity[3]" valueReference="25" description="air velocity in N incl. mean wind [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="rate_disturbance[1]" valueReference="26" description="angular-rate disturbance p_g, q_g, r_g [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rate_disturbance[2]" valueReference="27" description="angular-rate disturbance p_g, q_g, r_g [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rate_disturbance[3]" valueReference="28" description="angular-rate disturbance p_g, q_g, r_g [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="uvw[1]" valueReference="29" description="gust components u, v, w along the mean-wind axes [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="uvw[2]" valueReference="30" description="gust components u, v, w along the mean-wind axes [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="uvw[3]" valueReference="31" description="gust components u, v, w along the mean-wind axes [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="enabled" valueReference="32" description="wind on; off: the outputs are zero while the turbulence filters go on (tunable: switched in flight from the next step)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="24" dependencies="" dependenciesKind=""/>
      <Unknown index="25" dependencies="" dependenciesKind=""/>
      <Unknown index="26" dependencies="" dependenciesKind=""/>
      <Unknown index="27" dependencies="" dependenciesKind=""/>
      <Unknown index="28" dependencies="" dependenciesKind=""/>
      <Unknown index="29" dependencies="" dependenciesKind=""/>
      <Unknown index="30" dependencies="" dependenciesKind=""/>
      <Unknown index="31" dependencies="" dependenciesKind=""/>
      <Unknown index="32" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
