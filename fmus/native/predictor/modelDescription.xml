<?xml version="1.0" encoding="UTF-8"?>
<!-- The PredictorC FMU: fmi2_predictor.c (FMI 2) on the model in predictor_model.c; the value references and the
     guid are shared with them. The variables are those of the pythonfmu Predictor. Like it, PredictorC keeps the
     history of z on the grid of its first step: every step must have that size. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="PredictorC"
  guid="{fb4aa5bb-035b-40d7-97ac-d90c071bb81a}"
  description="Synchronization-based predictor in C, the twin of Predictor (thesis Section 4.3, (4.14a)-(4.31))"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="PredictorC"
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
      <File name="predictor_model.c"/>
      <File name="fmi2_predictor.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="kg">
      <BaseUnit kg="1"/>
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
    <Category name="logStatusError" description="errors: refused parameters, values, steps and calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <VendorAnnotations>
    <Tool name="quadrotor-cosim">
      <ParameterChecks>
        <String variable="form" allowed="known_delay known_delay_control unknown_lambda unknown_delay"/>
        <String variable="coordinates" allowed="pv sum"/>
        <String variable="control_source" allowed="applied nominal"/>
        <ExclusiveMin variable="lambda_estimate"/>
        <ExclusiveMin variable="mass"/>
        <ExclusiveMin variable="g"/>
      </ParameterChecks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="form" valueReference="0" description="known_delay | known_delay_control | unknown_lambda | unknown_delay: (4.14a) | (4.21) | (4.23)-(4.25) | (4.30)-(4.31)" causality="parameter" variability="fixed" initial="exact">
      <String start="known_delay"/>
    </ScalarVariable>
    <ScalarVariable name="enabled" valueReference="1" description="predictor on (DLY_PRED_ON); off: p_pred = p_D, v_pred = v_D, u_correction = 0. Tunable: a change between steps takes effect at the next step; z is integrated while off, so switching on gives a synchronized prediction" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="coordinates" valueReference="2" description="pv | sum: x = [p; v] (4.43) | [p + v; v] (4.44), errors in N^psi" causality="parameter" variability="fixed" initial="exact">
      <String start="pv"/>
    </ScalarVariable>
    <ScalarVariable name="control_source" valueReference="3" description="applied | nominal: integrate the applied control input u | u(z) = K z" causality="parameter" variability="fixed" initial="exact">
      <String start="applied"/>
    </ScalarVariable>
    <ScalarVariable name="delay" valueReference="4" description="known measurement delay D [s] (a multiple of the step)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delay_estimate" valueReference="5" description="delay estimate D0 [s] for unknown_delay (a multiple of the step)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.18" unit="s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lambda_estimate" valueReference="6" description="lambda of (4.11) (its estimate for unknown_lambda); 1 in (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mass" valueReference="7" description="vehicle mass m [kg], for the (4.45) mapping of the applied control" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.6" unit="kg" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="8" description="gravity [m/s^2], for the (4.45) mapping of the applied control" causality="parameter" variability="fixed" initial="exact">
      <Real start="9.800000000000001" unit="m/s2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[1,1]" valueReference="9" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.11"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[1,2]" valueReference="10" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[1,3]" valueReference="11" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[1,4]" valueReference="12" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.25"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[1,5]" valueReference="13" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[1,6]" valueReference="14" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[2,1]" valueReference="15" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[2,2]" valueReference="16" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.11"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[2,3]" valueReference="17" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[2,4]" valueReference="18" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[2,5]" valueReference="19" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.25"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[2,6]" valueReference="20" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[3,1]" valueReference="21" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[3,2]" valueReference="22" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[3,3]" valueReference="23" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.13"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[3,4]" valueReference="24" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[3,5]" valueReference="25" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[3,6]" valueReference="26" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.26"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[4,1]" valueReference="27" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.18"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[4,2]" valueReference="28" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[4,3]" valueReference="29" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[4,4]" valueReference="30" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.53"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[4,5]" valueReference="31" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[4,6]" valueReference="32" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[5,1]" valueReference="33" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[5,2]" valueReference="34" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.18"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[5,3]" valueReference="35" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[5,4]" valueReference="36" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[5,5]" valueReference="37" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.53"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[5,6]" valueReference="38" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[6,1]" valueReference="39" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[6,2]" valueReference="40" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[6,3]" valueReference="41" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.18"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[6,4]" valueReference="42" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[6,5]" valueReference="43" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke[6,6]" valueReference="44" description="K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.62"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,1]" valueReference="45" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.6274999999999999"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,2]" valueReference="46" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,3]" valueReference="47" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,4]" valueReference="48" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.7796999999999999"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,5]" valueReference="49" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[1,6]" valueReference="50" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,1]" valueReference="51" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,2]" valueReference="52" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.6274999999999999"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,3]" valueReference="53" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,4]" valueReference="54" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,5]" valueReference="55" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.7796999999999999"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[2,6]" valueReference="56" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,1]" valueReference="57" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,2]" valueReference="58" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,3]" valueReference="59" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.6415999999999999"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,4]" valueReference="60" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,5]" valueReference="61" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ke_tilde[3,6]" valueReference="62" description="K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: Section 4.5.1, (4.44))" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.8008999999999999"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,1]" valueReference="63" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-2"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,2]" valueReference="64" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,3]" valueReference="65" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,4]" valueReference="66" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-3"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,5]" valueReference="67" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,6]" valueReference="68" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,1]" valueReference="69" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,2]" valueReference="70" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-2"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,3]" valueReference="71" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,4]" valueReference="72" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,5]" valueReference="73" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-3"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,6]" valueReference="74" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,1]" valueReference="75" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,2]" valueReference="76" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,3]" valueReference="77" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-2"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,4]" valueReference="78" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,5]" valueReference="79" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,6]" valueReference="80" description="nominal gain u(z) = K z for control_source nominal, 3 x 6" causality="parameter" variability="fixed" initial="exact">
      <Real start="-3"/>
    </ScalarVariable>
    <ScalarVariable name="p_D[1]" valueReference="81" description="delayed measured position p(t - D) in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_D[2]" valueReference="82" description="delayed measured position p(t - D) in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_D[3]" valueReference="83" description="delayed measured position p(t - D) in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v_D[1]" valueReference="84" description="delayed measured velocity v(t - D) in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_D[2]" valueReference="85" description="delayed measured velocity v(t - D) in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_D[3]" valueReference="86" description="delayed measured velocity v(t - D) in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="psi" valueReference="87" description="measured yaw (undelayed) [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot" valueReference="88" description="measured yaw rate chi = psi_dot (undelayed) [rad/s]" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[1]" valueReference="89" description="reference position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[2]" valueReference="90" description="reference position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[3]" valueReference="91" description="reference position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[1]" valueReference="92" description="reference velocity in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[2]" valueReference="93" description="reference velocity in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[3]" valueReference="94" description="reference velocity in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[1]" valueReference="95" description="reference acceleration in N [m/s^2] (removed from u: u - R_psi^T a_d)" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[2]" valueReference="96" description="reference acceleration in N [m/s^2] (removed from u: u - R_psi^T a_d)" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[3]" valueReference="97" description="reference acceleration in N [m/s^2] (removed from u: u - R_psi^T a_d)" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u[1]" valueReference="98" description="applied virtual control u^psi (OuterLoop output u) [m/s^2]" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="99" description="applied virtual control u^psi (OuterLoop output u) [m/s^2]" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="100" description="applied virtual control u^psi (OuterLoop output u) [m/s^2]" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="p_pred[1]" valueReference="101" description="predicted position in N [m] (p_D when off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_pred[2]" valueReference="102" description="predicted position in N [m] (p_D when off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_pred[3]" valueReference="103" description="predicted position in N [m] (p_D when off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v_pred[1]" valueReference="104" description="predicted velocity in N [m/s] (v_D when off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_pred[2]" valueReference="105" description="predicted velocity in N [m/s] (v_D when off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_pred[3]" valueReference="106" description="predicted velocity in N [m/s] (v_D when off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="u_correction[1]" valueReference="107" description="-K~_e (z_D - x_D) in N^psi, for the OuterLoop's u_offset [m/s^2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u_correction[2]" valueReference="108" description="-K~_e (z_D - x_D) in N^psi, for the OuterLoop's u_offset [m/s^2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u_correction[3]" valueReference="109" description="-K~_e (z_D - x_D) in N^psi, for the OuterLoop's u_offset [m/s^2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="z[1]" valueReference="110" description="prediction state z in the chosen coordinates" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[2]" valueReference="111" description="prediction state z in the chosen coordinates" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[3]" valueReference="112" description="prediction state z in the chosen coordinates" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[4]" valueReference="113" description="prediction state z in the chosen coordinates" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[5]" valueReference="114" description="prediction state z in the chosen coordinates" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z[6]" valueReference="115" description="prediction state z in the chosen coordinates" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="prediction_error[1]" valueReference="116" description="z(t - D) - x_D (z(t - D0) - x_D for unknown_delay)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="prediction_error[2]" valueReference="117" description="z(t - D) - x_D (z(t - D0) - x_D for unknown_delay)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="prediction_error[3]" valueReference="118" description="z(t - D) - x_D (z(t - D0) - x_D for unknown_delay)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="prediction_error[4]" valueReference="119" description="z(t - D) - x_D (z(t - D0) - x_D for unknown_delay)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="prediction_error[5]" valueReference="120" description="z(t - D) - x_D (z(t - D0) - x_D for unknown_delay)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="prediction_error[6]" valueReference="121" description="z(t - D) - x_D (z(t - D0) - x_D for unknown_delay)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="102" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="103" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="104" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="105" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="106" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="107" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="108" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="109" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="110" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="111" dependencies="" dependenciesKind=""/>
      <Unknown index="112" dependencies="" dependenciesKind=""/>
      <Unknown index="113" dependencies="" dependenciesKind=""/>
      <Unknown index="114" dependencies="" dependenciesKind=""/>
      <Unknown index="115" dependencies="" dependenciesKind=""/>
      <Unknown index="116" dependencies="" dependenciesKind=""/>
      <Unknown index="117" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="118" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="119" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="120" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="121" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="122" dependencies="82 83 84 85 86 87 88 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
