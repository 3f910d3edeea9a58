<?xml version="1.0" encoding="UTF-8"?>
<!-- The AttitudeControllerC FMU: attitude_controller_model.c (the equations) and fmi2_attitude_controller.c (the FMI 2
     wrapper) implement it; the value references and the guid are shared with the latter. The variables are those of the pythonfmu AttitudeController (fmus/components/attitude_controller_fmu.py). -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="AttitudeControllerC"
  guid="{3b8f6d52-9c1e-4a7b-b0d4-6e2a91c5f873}"
  description="Inner loop in C, the twin of AttitudeController: PID on Euler angles (3.15), yaw PID (4.41a), Section 3.4 PD with feed-forward"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="AttitudeControllerC"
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
      <File name="attitude_controller_model.c"/>
      <File name="fmi2_attitude_controller.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit rad="1" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused parameters, values and calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <VendorAnnotations>
    <Tool name="quadrotor-cosim">
      <ParameterChecks>
        <String variable="torque_mode" allowed="virtual_control simplified pd_feedforward"/>
        <ExclusiveMin variable="J"/>
      </ParameterChecks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="torque_mode" valueReference="0" description="pd_feedforward | simplified | virtual_control" causality="parameter" variability="fixed" initial="exact">
      <String start="pd_feedforward"/>
    </ScalarVariable>
    <ScalarVariable name="J[1]" valueReference="1" description="principal moments of inertia [kg m^2]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.03" unit="kg.m2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="J[2]" valueReference="2" description="principal moments of inertia [kg m^2]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.03" unit="kg.m2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="J[3]" valueReference="3" description="principal moments of inertia [kg m^2]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" unit="kg.m2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="kp[1]" valueReference="4" description="proportional gains k_p^a (k_eta in Section 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="4" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="kp[2]" valueReference="5" description="proportional gains k_p^a (k_eta in Section 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="4" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="kp[3]" valueReference="6" description="proportional gains k_p^a (k_eta in Section 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="4" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[1]" valueReference="7" description="integral gains k_i^a" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[2]" valueReference="8" description="integral gains k_i^a" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[3]" valueReference="9" description="integral gains k_i^a" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="kd[1]" valueReference="10" description="derivative gains k_d^a (k_omega in Section 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="kd[2]" valueReference="11" description="derivative gains k_d^a (k_omega in Section 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="kd[3]" valueReference="12" description="derivative gains k_d^a (k_omega in Section 3.4)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="integral_limit[1]" valueReference="13" description="anti-windup clamp of the integral; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="integral_limit[2]" valueReference="14" description="anti-windup clamp of the integral; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="integral_limit[3]" valueReference="15" description="anti-windup clamp of the integral; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_limit[1]" valueReference="16" description="torque limits [N m]; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="N.m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_limit[2]" valueReference="17" description="torque limits [N m]; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="N.m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_limit[3]" valueReference="18" description="torque limits [N m]; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="N.m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta[1]" valueReference="19" description="measured roll, pitch, yaw [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[2]" valueReference="20" description="measured roll, pitch, yaw [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[3]" valueReference="21" description="measured roll, pitch, yaw [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="omega[1]" valueReference="22" description="measured body rates [rad/s]" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[2]" valueReference="23" description="measured body rates [rad/s]" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[3]" valueReference="24" description="measured body rates [rad/s]" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta_d[1]" valueReference="25" description="reference roll, pitch, yaw [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta_d[2]" valueReference="26" description="reference roll, pitch, yaw [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta_d[3]" valueReference="27" description="reference roll, pitch, yaw [rad]" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta_d_dot[1]" valueReference="28" description="reference Euler rates [rad/s] (yaw from the reference)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta_d_dot[2]" valueReference="29" description="reference Euler rates [rad/s] (yaw from the reference)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta_d_dot[3]" valueReference="30" description="reference Euler rates [rad/s] (yaw from the reference)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta_d_ddot[1]" valueReference="31" description="reference Euler accelerations [rad/s^2] (feed-forward)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="eta_d_ddot[2]" valueReference="32" description="reference Euler accelerations [rad/s^2] (feed-forward)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="eta_d_ddot[3]" valueReference="33" description="reference Euler accelerations [rad/s^2] (feed-forward)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="34" description="body torque tau^b [N m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="35" description="body torque tau^b [N m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="36" description="body torque tau^b [N m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
