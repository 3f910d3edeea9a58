<?xml version="1.0" encoding="UTF-8"?>
<!-- The IbvsControllerC FMU: fmi2_ibvs_controller.c (FMI 2) on the model in ibvs_controller_model.c; the value references and the
     guid are shared with them. The variables are those of the pythonfmu IbvsController. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="IbvsControllerC"
  guid="{b851b71c-04c2-4624-878b-725d430c8e54}"
  description="IBVS outer loop in C, the twin of IbvsController: u = K (x - x*) with the unknown-lambda predictor (thesis Section 4.4.2, (4.46)-(4.47), (4.23)-(4.25))"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="IbvsControllerC"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="false"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="false"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="ibvs_controller_model.c"/>
      <File name="fmi2_ibvs_controller.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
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
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <VendorAnnotations>
    <Tool name="quadrotor-cosim">
      <ParameterChecks>
        <ExclusiveMin variable="lambda_estimate"/>
        <ExclusiveMin variable="mass"/>
        <ExclusiveMin variable="g"/>
      </ParameterChecks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="q_star[1]" valueReference="0" description="desired features q* (Camera q_star; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.1" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_star[2]" valueReference="1" description="desired features q* (Camera q_star; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_star[3]" valueReference="2" description="desired features q* (Camera q_star; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_star" valueReference="3" description="desired object orientation alpha* [rad] (Camera alpha_star; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8840959433223891" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,1]" valueReference="4" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="2"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,2]" valueReference="5" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,3]" valueReference="6" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,4]" valueReference="7" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,5]" valueReference="8" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,6]" valueReference="9" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,1]" valueReference="10" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,2]" valueReference="11" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="2"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,3]" valueReference="12" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,4]" valueReference="13" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,5]" valueReference="14" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,6]" valueReference="15" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,1]" valueReference="16" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,2]" valueReference="17" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,3]" valueReference="18" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="2"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,4]" valueReference="19" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,5]" valueReference="20" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,6]" valueReference="21" description="u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,1]" valueReference="22" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5876"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,2]" valueReference="23" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,3]" valueReference="24" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,4]" valueReference="25" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.8201000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,5]" valueReference="26" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,6]" valueReference="27" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,1]" valueReference="28" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,2]" valueReference="29" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5876"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,3]" valueReference="30" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,4]" valueReference="31" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,5]" valueReference="32" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.8201000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,6]" valueReference="33" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,1]" valueReference="34" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,2]" valueReference="35" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,3]" valueReference="36" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.6026"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,4]" valueReference="37" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,5]" valueReference="38" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,6]" valueReference="39" description="K~_e of (4.25), 3 x 6 (default: printed, Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.8468"/>
    </ScalarVariable>
    <ScalarVariable name="predictor_enabled" valueReference="40" description="predictor (4.23)-(4.25) on; off: u = K (x_D - x*). Tunable: a change takes effect at the next step; z runs while off (synchronized when switched on)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="delay" valueReference="41" description="camera-link delay D [s] (a multiple of the step)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lambda_estimate" valueReference="42" description="lambda^ = estimate of 1/z* (Section 4.5.2: upper bound 1.05)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.05" unit="1/m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="velocity_delayed" valueReference="43" description="the velocity input is already delayed by D" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="mass" valueReference="44" description="vehicle mass m [kg] (4.45)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.6" unit="kg" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="45" description="gravity [m/s^2] (4.45)" causality="parameter" variability="fixed" initial="exact">
      <Real start="9.800000000000001" unit="m/s2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="46" description="image-moment features q(t - D) (Camera q, delayed link)" causality="input" variability="continuous">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="47" description="image-moment features q(t - D) (Camera q, delayed link)" causality="input" variability="continuous">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="48" description="image-moment features q(t - D) (Camera q, delayed link)" causality="input" variability="continuous">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="features_valid" valueReference="49" description="1: q, alpha valid (Camera features_valid, delayed link)" causality="input" variability="continuous">
      <Real start="1" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="alpha" valueReference="50" description="object orientation alpha(t - D) [rad] (Camera alpha, delayed link)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="v[1]" valueReference="51" description="velocity in N [m/s] (Measurements v_meas or plant v)" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[2]" valueReference="52" description="velocity in N [m/s] (Measurements v_meas or plant v)" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[3]" valueReference="53" description="velocity in N [m/s] (Measurements v_meas or plant v)" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta[1]" valueReference="54" description="roll, pitch, yaw [rad] (plant eta)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[2]" valueReference="55" description="roll, pitch, yaw [rad] (plant eta)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[3]" valueReference="56" description="roll, pitch, yaw [rad] (plant eta)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot" valueReference="57" description="yaw rate [rad/s] (plant eta_dot[3])" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="T" valueReference="58" description="thrust [N] (4.45a)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="phi_d" valueReference="59" description="roll reference [rad] (4.45b)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_d" valueReference="60" description="pitch reference [rad] (4.45c)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="psi_d_out" valueReference="61" description="yaw reference from alpha [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="u[1]" valueReference="62" description="virtual control u^v = u^psi [m/s^2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="63" description="virtual control u^v = u^psi [m/s^2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="64" description="virtual control u^v = u^psi [m/s^2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="65" description="0 servoing, 1 features lost" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[1]" valueReference="66" description="predictor state z in x = [q - v^v; v^v]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[2]" valueReference="67" description="predictor state z in x = [q - v^v; v^v]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[3]" valueReference="68" description="predictor state z in x = [q - v^v; v^v]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[4]" valueReference="69" description="predictor state z in x = [q - v^v; v^v]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[5]" valueReference="70" description="predictor state z in x = [q - v^v; v^v]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[6]" valueReference="71" description="predictor state z in x = [q - v^v; v^v]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="59" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="60" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="61" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="62" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="63" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="64" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="65" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="66" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="67" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="68" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="69" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="70" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="71" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="72" dependencies="47 48 49 50 51 52 53 54 55 56 57 58" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
