<?xml version="1.0" encoding="UTF-8"?>
<!-- The MeasurementsC FMU: fmi2_measurements.c (FMI 2) on the model in measurements_model.c; the value references
     and the guid are shared with them. The variables are those of the pythonfmu Measurements. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="MeasurementsC"
  guid="{b6106d92-a296-4420-8414-d07803c3ec44}"
  description="Vicon + AHRS measurements in C, the twin of Measurements: noise and bias walks from numpy's streams, sample-and-hold, velocity filter"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="MeasurementsC"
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
      <File name="measurements_model.c"/>
      <File name="fmi2_measurements.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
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
    <Unit name="rad/s0.5"/>
    <Unit name="rad/s1.5"/>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused parameters, values and calls"/>
    <Category name="logStatusWarning" description="warnings: a Vicon rate above 200 Hz, a step that does not divide a sample period"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <VendorAnnotations>
    <Tool name="quadrotor-cosim">
      <ParameterChecks>
        <ExclusiveMin variable="vicon_rate"/>
      </ParameterChecks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="vicon_rate" valueReference="0" description="Vicon sample rate [Hz] (up to 200 Hz, Section 2.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="100" unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="position_noise[1]" valueReference="1" description="Vicon position noise std per axis [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="position_noise[2]" valueReference="2" description="Vicon position noise std per axis [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="position_noise[3]" valueReference="3" description="Vicon position noise std per axis [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="velocity_filter_time_constant" valueReference="4" description="tau of the velocity estimate v = s/(tau s + 1) p at the Vicon rate [s]; 0 = difference" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.02" unit="s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v0[1]" valueReference="5" description="velocity estimate at the start time [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v0[2]" valueReference="6" description="velocity estimate at the start time [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v0[3]" valueReference="7" description="velocity estimate at the start time [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="ahrs_rate" valueReference="8" description="AHRS sample rate [Hz]; 0 = a sample at every FMU step" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta_noise[1]" valueReference="9" description="AHRS angle noise std [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.008726646259971648" unit="rad" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta_noise[2]" valueReference="10" description="AHRS angle noise std [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.008726646259971648" unit="rad" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta_noise[3]" valueReference="11" description="AHRS angle noise std [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.008726646259971648" unit="rad" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_noise[1]" valueReference="12" description="AHRS body-rate noise std [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.01" unit="rad/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_noise[2]" valueReference="13" description="AHRS body-rate noise std [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.01" unit="rad/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_noise[3]" valueReference="14" description="AHRS body-rate noise std [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.01" unit="rad/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta_bias[1]" valueReference="15" description="constant AHRS angle bias [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta_bias[2]" valueReference="16" description="constant AHRS angle bias [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta_bias[3]" valueReference="17" description="constant AHRS angle bias [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="omega_bias[1]" valueReference="18" description="constant AHRS body-rate (gyro) bias [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_bias[2]" valueReference="19" description="constant AHRS body-rate (gyro) bias [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_bias[3]" valueReference="20" description="constant AHRS body-rate (gyro) bias [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta_bias_random_walk[1]" valueReference="21" description="random-walk angle bias [rad/sqrt(s)]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s0.5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta_bias_random_walk[2]" valueReference="22" description="random-walk angle bias [rad/sqrt(s)]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s0.5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta_bias_random_walk[3]" valueReference="23" description="random-walk angle bias [rad/sqrt(s)]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s0.5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_bias_random_walk[1]" valueReference="24" description="random-walk rate bias [rad/s/sqrt(s)]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s1.5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_bias_random_walk[2]" valueReference="25" description="random-walk rate bias [rad/s/sqrt(s)]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s1.5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_bias_random_walk[3]" valueReference="26" description="random-walk rate bias [rad/s/sqrt(s)]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s1.5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="noise" valueReference="27" description="master switch: false turns all noise and bias off" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="28" description="random seed (the master sets it per component from the scenario seed)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="p[1]" valueReference="29" description="true position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="30" description="true position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="31" description="true position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="eta[1]" valueReference="32" description="true roll, pitch, yaw [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[2]" valueReference="33" description="true roll, pitch, yaw [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[3]" valueReference="34" description="true roll, pitch, yaw [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="omega[1]" valueReference="35" description="true body rates [rad/s]" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[2]" valueReference="36" description="true body rates [rad/s]" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[3]" valueReference="37" description="true body rates [rad/s]" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="p_meas[1]" valueReference="38" description="Vicon position in N [m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_meas[2]" valueReference="39" description="Vicon position in N [m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_meas[3]" valueReference="40" description="Vicon position in N [m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v_meas[1]" valueReference="41" description="velocity estimate in N [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_meas[2]" valueReference="42" description="velocity estimate in N [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_meas[3]" valueReference="43" description="velocity estimate in N [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta_meas[1]" valueReference="44" description="AHRS roll, pitch, yaw [rad] (roll, yaw in (-pi, pi])" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta_meas[2]" valueReference="45" description="AHRS roll, pitch, yaw [rad] (roll, yaw in (-pi, pi])" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta_meas[3]" valueReference="46" description="AHRS roll, pitch, yaw [rad] (roll, yaw in (-pi, pi])" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="omega_meas[1]" valueReference="47" description="AHRS body rates [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_meas[2]" valueReference="48" description="AHRS body rates [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_meas[3]" valueReference="49" description="AHRS body rates [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_meas" valueReference="50" description="yaw rate of (2.8) from eta_meas, omega_meas [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="39" dependencies="30 31 32" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="40" dependencies="30 31 32" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="41" dependencies="30 31 32" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="42" dependencies="30 31 32" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="43" dependencies="30 31 32" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="44" dependencies="30 31 32" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="45" dependencies="33 34 35" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="46" dependencies="33 34 35" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="47" dependencies="33 34 35" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="48" dependencies="36 37 38" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="49" dependencies="36 37 38" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="50" dependencies="36 37 38" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="51" dependencies="33 34 35 36 37 38" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
