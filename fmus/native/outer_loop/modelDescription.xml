<?xml version="1.0" encoding="UTF-8"?>
<!-- The OuterLoopC FMU: fmi2_outer_loop.c (FMI 2) on the model in outer_loop_model.c; the value references and the
     guid are shared with them. The variables are those of the pythonfmu OuterLoop. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="OuterLoopC"
  guid="{2d5f4508-1405-4066-952d-590c9d021829}"
  description="Outer-loop controller in C, the twin of OuterLoop: nested saturation in B or N^psi, or u = Kx in N^psi (thesis Ch. 3-5)"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="OuterLoopC"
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
      <File name="outer_loop_model.c"/>
      <File name="fmi2_outer_loop.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused parameters, values and calls"/>
    <Category name="logStatusWarning" description="warnings: design conditions that fail"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <VendorAnnotations>
    <Tool name="quadrotor-cosim">
      <ParameterChecks>
        <String variable="controller" allowed="body_nested body_nested_integral body_tracking npsi_nested npsi_linear"/>
        <String variable="saturation" allowed="smooth hard"/>
        <ExclusiveMin variable="mass"/>
        <ExclusiveMin variable="g"/>
        <ExclusiveMin variable="k1"/>
        <ExclusiveMin variable="k2"/>
        <ExclusiveMin variable="k3"/>
        <ExclusiveMin variable="M1"/>
        <ExclusiveMin variable="L1"/>
        <ExclusiveMin variable="M2"/>
        <ExclusiveMin variable="L2"/>
        <ExclusiveMin variable="M3"/>
        <ExclusiveMin variable="L3"/>
      </ParameterChecks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="controller" valueReference="0" description="body_nested | body_nested_integral | body_tracking | npsi_nested | npsi_linear" causality="parameter" variability="fixed" initial="exact">
      <String start="body_nested"/>
    </ScalarVariable>
    <ScalarVariable name="saturation" valueReference="1" description="smooth (3.18) | hard; tunable (from the next step)" causality="parameter" variability="tunable" initial="exact">
      <String start="smooth"/>
    </ScalarVariable>
    <ScalarVariable name="mass" valueReference="2" description="vehicle mass m [kg]" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.6" unit="kg" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="3" description="gravity [m/s^2]" causality="parameter" variability="fixed" initial="exact">
      <Real start="9.800000000000001" unit="m/s2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="integral" valueReference="4" description="integral term for npsi_nested and body_tracking (Remark 3.3); tunable: switched on, the integrator starts from xi = 0 at the next step" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="k1[1]" valueReference="5" description="innermost gain, per axis (Remark 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.9" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="k1[2]" valueReference="6" description="innermost gain, per axis (Remark 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.9" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="k1[3]" valueReference="7" description="innermost gain, per axis (Remark 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.9" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2[1]" valueReference="8" description="middle gain, per axis (Remark 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2[2]" valueReference="9" description="middle gain, per axis (Remark 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2[3]" valueReference="10" description="middle gain, per axis (Remark 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="k3[1]" valueReference="11" description="outer gain (integral controllers), per axis (Remark 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.6" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="k3[2]" valueReference="12" description="outer gain (integral controllers), per axis (Remark 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.6" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="k3[3]" valueReference="13" description="outer gain (integral controllers), per axis (Remark 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.6" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M1[1]" valueReference="14" description="bound of Sigma_1, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.6094134981" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M1[2]" valueReference="15" description="bound of Sigma_1, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.6094134981" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M1[3]" valueReference="16" description="bound of Sigma_1, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.6094134981" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L1[1]" valueReference="17" description="linear bound of Sigma_1, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.603319363119" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L1[2]" valueReference="18" description="linear bound of Sigma_1, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.603319363119" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L1[3]" valueReference="19" description="linear bound of Sigma_1, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.603319363119" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M2[1]" valueReference="20" description="bound of Sigma_2, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.8163" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M2[2]" valueReference="21" description="bound of Sigma_2, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.8163" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M2[3]" valueReference="22" description="bound of Sigma_2, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.8163" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L2[1]" valueReference="23" description="linear bound of Sigma_2, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.778137" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L2[2]" valueReference="24" description="linear bound of Sigma_2, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.778137" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L2[3]" valueReference="25" description="linear bound of Sigma_2, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.778137" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M3[1]" valueReference="26" description="bound of Sigma_3, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M3[2]" valueReference="27" description="bound of Sigma_3, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M3[3]" valueReference="28" description="bound of Sigma_3, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L3[1]" valueReference="29" description="linear bound of Sigma_3, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.274999999999999" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L3[2]" valueReference="30" description="linear bound of Sigma_3, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.274999999999999" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L3[3]" valueReference="31" description="linear bound of Sigma_3, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.274999999999999" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,1]" valueReference="32" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-2"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,2]" valueReference="33" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,3]" valueReference="34" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,4]" valueReference="35" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-3"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,5]" valueReference="36" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,6]" valueReference="37" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,1]" valueReference="38" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,2]" valueReference="39" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-2"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,3]" valueReference="40" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,4]" valueReference="41" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,5]" valueReference="42" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-3"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,6]" valueReference="43" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,1]" valueReference="44" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,2]" valueReference="45" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,3]" valueReference="46" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-2"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,4]" valueReference="47" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,5]" valueReference="48" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,6]" valueReference="49" description="gain of npsi_linear, u = K [p^psi; v^psi] (4.43)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-3"/>
    </ScalarVariable>
    <ScalarVariable name="p[1]" valueReference="50" description="measured position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="51" description="measured position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="52" description="measured position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v[1]" valueReference="53" description="measured velocity in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[2]" valueReference="54" description="measured velocity in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[3]" valueReference="55" description="measured velocity in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta[1]" valueReference="56" description="measured attitude [phi, theta, psi] [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[2]" valueReference="57" description="measured attitude [phi, theta, psi] [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[3]" valueReference="58" description="measured attitude [phi, theta, psi] [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="omega[1]" valueReference="59" description="measured body rates omega^b [rad/s] (body-frame integrator)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[2]" valueReference="60" description="measured body rates omega^b [rad/s] (body-frame integrator)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[3]" valueReference="61" description="measured body rates omega^b [rad/s] (body-frame integrator)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot" valueReference="62" description="measured yaw rate [rad/s] (N^psi integrator)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[1]" valueReference="63" description="reference position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[2]" valueReference="64" description="reference position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[3]" valueReference="65" description="reference position in N [m]" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[1]" valueReference="66" description="reference velocity in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[2]" valueReference="67" description="reference velocity in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[3]" valueReference="68" description="reference velocity in N [m/s]" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[1]" valueReference="69" description="reference acceleration in N [m/s^2]" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[2]" valueReference="70" description="reference acceleration in N [m/s^2]" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[3]" valueReference="71" description="reference acceleration in N [m/s^2]" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="psi_d" valueReference="72" description="reference yaw [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="u_offset[1]" valueReference="73" description="N^psi virtual-control offset added to u^psi before (4.45), e.g. the Predictor's u_correction [m/s^2]; ignored by the body-frame controllers" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u_offset[2]" valueReference="74" description="N^psi virtual-control offset added to u^psi before (4.45), e.g. the Predictor's u_correction [m/s^2]; ignored by the body-frame controllers" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u_offset[3]" valueReference="75" description="N^psi virtual-control offset added to u^psi before (4.45), e.g. the Predictor's u_correction [m/s^2]; ignored by the body-frame controllers" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="T" valueReference="76" description="thrust [N]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="phi_d" valueReference="77" description="roll reference [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_d" valueReference="78" description="pitch reference [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="psi_d_out" valueReference="79" description="yaw reference passed to the inner loop [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="phi_m" valueReference="80" description="roll bound implied by the saturation levels [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_m" valueReference="81" description="pitch bound implied by the saturation levels [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="T_max" valueReference="82" description="thrust bound implied by the saturation levels [N] (0: none)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="u[1]" valueReference="83" description="virtual control of the controller's frame [m/s^2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="84" description="virtual control of the controller's frame [m/s^2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="85" description="virtual control of the controller's frame [m/s^2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="77" dependencies="51 52 53 54 55 56 57 58 59 64 65 66 67 68 69 70 71 72 74 75 76" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="78" dependencies="51 52 53 54 55 56 57 58 59 64 65 66 67 68 69 70 71 72 74 75 76" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="79" dependencies="51 52 53 54 55 56 57 58 59 64 65 66 67 68 69 70 71 72 74 75 76" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="80" dependencies="73" dependenciesKind="dependent"/>
      <Unknown index="81" dependencies="" dependenciesKind=""/>
      <Unknown index="82" dependencies="" dependenciesKind=""/>
      <Unknown index="83" dependencies="" dependenciesKind=""/>
      <Unknown index="84" dependencies="51 52 53 54 55 56 57 58 59 64 65 66 67 68 69 70 71 72 74 75 76" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="85" dependencies="51 52 53 54 55 56 57 58 59 64 65 66 67 68 69 70 71 72 74 75 76" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="86" dependencies="51 52 53 54 55 56 57 58 59 64 65 66 67 68 69 70 71 72 74 75 76" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
