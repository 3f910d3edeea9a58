<?xml version="1.0" encoding="UTF-8"?>
<!-- The QuadrotorPlantC FMU: quadrotor_plant_model.c holds the equations, fmi2_quadrotor_plant.c the FMI 2 functions;
     the value references and the guid are shared with the latter. The variables are those of the pythonfmu
     QuadrotorPlant (fmus/components/quadrotor_plant_fmu.py), copied from its model description. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="QuadrotorPlantC"
  guid="{2ffe37be-009c-43b9-ad79-7890366bdc6a}"
  description="Quadrotor rigid-body plant of Section 2.1 (NED) in C, the twin of QuadrotorPlant: optional rotors, drag, wind, ideal attitude, ground"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="QuadrotorPlantC"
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
      <File name="fmi2_quadrotor_plant.c"/>
      <File name="quadrotor_plant_model.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N.s2">
      <BaseUnit kg="1" m="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
    <Category name="logStatusWarning" description="warnings: a parameter combination that works but is probably not meant"/>
    <Category name="logStatusError" description="errors: refused parameters, values and calls, failed steps"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.001"/>
  <VendorAnnotations>
    <Tool name="quadrotor-cosim">
      <ParameterChecks>
        <String variable="input_mode" allowed="thrust_torque rotor_speeds"/>
        <ExclusiveMin variable="mass"/>
        <ExclusiveMin variable="J"/>
        <ExclusiveMin variable="arm_length"/>
        <ExclusiveMin variable="thrust_coefficient"/>
        <ExclusiveMin variable="torque_ratio"/>
        <ExclusiveMin variable="max_substep"/>
      </ParameterChecks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="mass" valueReference="0" description="mass m [kg] (Table 3.1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.6" unit="kg" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="J[1]" valueReference="1" description="principal moments of inertia [kg m^2] (Table 3.1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.03" unit="kg.m2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="J[2]" valueReference="2" description="principal moments of inertia [kg m^2] (Table 3.1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.03" unit="kg.m2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="J[3]" valueReference="3" description="principal moments of inertia [kg m^2] (Table 3.1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" unit="kg.m2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="4" description="gravity [m/s^2] (9.8 reproduces the thesis' T_max and M)" causality="parameter" variability="fixed" initial="exact">
      <Real start="9.800000000000001" unit="m/s2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_length" valueReference="5" description="motor distance l to the centre of mass [m] (Table 3.1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.25" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_inertia" valueReference="6" description="rotor inertia J_r [kg m^2] (Table 3.1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0002" unit="kg.m2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_coefficient" valueReference="7" description="c_f in f_i = c_f Omega_i^2 [N s^2]" causality="parameter" variability="fixed" initial="exact">
      <Real start="8.5e-06" unit="N.s2" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_ratio" valueReference="8" description="alpha = c_tau / c_f of (2.7) [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.016" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="input_mode" valueReference="9" description="thrust_torque: inputs T, tau; rotor_speeds: Omega[1..4]" causality="parameter" variability="fixed" initial="exact">
      <String start="thrust_torque"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_inertia_torques" valueReference="10" description="add tau_g and tau_r (Section 3.4 unmodelled dynamics)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="drag_coefficient" valueReference="11" description="kappa of the body drag F_drag [N s/m]; 0 = off" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="N.s/m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="motor_time_constant" valueReference="12" description="first-order motor lag [s]; 0 = off" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_speed_min" valueReference="13" description="rotor speed limit [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_speed_max" valueReference="14" description="rotor speed limit [rad/s]; 0 = no limit" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ideal_attitude" valueReference="15" description="the attitude follows eta_cmd exactly (outer-loop model)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="ground_contact" valueReference="16" description="a flat ground at z = ground_z: inelastic contact, Coulomb friction, held level while touching (fmus.models.rigid_body); false = no ground" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="ground_z" valueReference="17" description="height of the ground in N, z down [m] (ground_contact)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ground_friction" valueReference="18" description="Coulomb friction coefficient mu of the ground (ground_contact)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="1" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="max_substep" valueReference="19" description="longest RK4 sub-step [s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p0[1]" valueReference="20" description="initial position in N [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p0[2]" valueReference="21" description="initial position in N [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p0[3]" valueReference="22" description="initial position in N [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v0[1]" valueReference="23" description="initial velocity in N [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v0[2]" valueReference="24" description="initial velocity in N [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v0[3]" valueReference="25" description="initial velocity in N [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta0[1]" valueReference="26" description="initial roll, pitch, yaw [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta0[2]" valueReference="27" description="initial roll, pitch, yaw [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta0[3]" valueReference="28" description="initial roll, pitch, yaw [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="omega0[1]" valueReference="29" description="initial body rates [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega0[2]" valueReference="30" description="initial body rates [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega0[3]" valueReference="31" description="initial body rates [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="T" valueReference="32" description="thrust along -b3 [N]" causality="input" variability="continuous">
      <Real start="0" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="33" description="body torque tau^b [N m]" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="34" description="body torque tau^b [N m]" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="35" description="body torque tau^b [N m]" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_speed_cmd[1]" valueReference="36" description="rotor speed commands [rad/s] (input_mode rotor_speeds)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_speed_cmd[2]" valueReference="37" description="rotor speed commands [rad/s] (input_mode rotor_speeds)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_speed_cmd[3]" valueReference="38" description="rotor speed commands [rad/s] (input_mode rotor_speeds)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_speed_cmd[4]" valueReference="39" description="rotor speed commands [rad/s] (input_mode rotor_speeds)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta_cmd[1]" valueReference="40" description="commanded roll, pitch, yaw [rad] (ideal_attitude)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta_cmd[2]" valueReference="41" description="commanded roll, pitch, yaw [rad] (ideal_attitude)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta_cmd[3]" valueReference="42" description="commanded roll, pitch, yaw [rad] (ideal_attitude)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="force[1]" valueReference="43" description="external force in N [N] (disturbance)" causality="input" variability="continuous">
      <Real start="0" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force[2]" valueReference="44" description="external force in N [N] (disturbance)" causality="input" variability="continuous">
      <Real start="0" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force[3]" valueReference="45" description="external force in N [N] (disturbance)" causality="input" variability="continuous">
      <Real start="0" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="wind_velocity[1]" valueReference="46" description="air velocity in N [m/s] (drag)" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_velocity[2]" valueReference="47" description="air velocity in N [m/s] (drag)" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_velocity[3]" valueReference="48" description="air velocity in N [m/s] (drag)" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_rate[1]" valueReference="49" description="angular-rate disturbance [rad/s] (Section 3.4 wind)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_rate[2]" valueReference="50" description="angular-rate disturbance [rad/s] (Section 3.4 wind)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_rate[3]" valueReference="51" description="angular-rate disturbance [rad/s] (Section 3.4 wind)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="p[1]" valueReference="52" description="position in N [m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="53" description="position in N [m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="54" description="position in N [m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v[1]" valueReference="55" description="velocity in N [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[2]" valueReference="56" description="velocity in N [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[3]" valueReference="57" description="velocity in N [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta[1]" valueReference="58" description="roll, pitch, yaw [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[2]" valueReference="59" description="roll, pitch, yaw [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[3]" valueReference="60" description="roll, pitch, yaw [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="omega[1]" valueReference="61" description="body rates [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[2]" valueReference="62" description="body rates [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[3]" valueReference="63" description="body rates [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta_dot[1]" valueReference="64" description="Euler-angle rates [rad/s] (2.8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta_dot[2]" valueReference="65" description="Euler-angle rates [rad/s] (2.8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="eta_dot[3]" valueReference="66" description="Euler-angle rates [rad/s] (2.8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_speed[1]" valueReference="67" description="rotor speeds [rad/s] (when simulated)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_speed[2]" valueReference="68" description="rotor speeds [rad/s] (when simulated)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_speed[3]" valueReference="69" description="rotor speeds [rad/s] (when simulated)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_speed[4]" valueReference="70" description="rotor speeds [rad/s] (when simulated)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="landed" valueReference="71" description="at rest on the ground: touching it, v = 0 (ground_contact)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="53" dependencies="" dependenciesKind=""/>
      <Unknown index="54" dependencies="" dependenciesKind=""/>
      <Unknown index="55" dependencies="" dependenciesKind=""/>
      <Unknown index="56" dependencies="" dependenciesKind=""/>
      <Unknown index="57" dependencies="" dependenciesKind=""/>
      <Unknown index="58" dependencies="" dependenciesKind=""/>
      <Unknown index="59" dependencies="" dependenciesKind=""/>
      <Unknown index="60" dependencies="" dependenciesKind=""/>
      <Unknown index="61" dependencies="" dependenciesKind=""/>
      <Unknown index="62" dependencies="" dependenciesKind=""/>
      <Unknown index="63" dependencies="" dependenciesKind=""/>
      <Unknown index="64" dependencies="" dependenciesKind=""/>
      <Unknown index="65" dependencies="" dependenciesKind=""/>
      <Unknown index="66" dependencies="" dependenciesKind=""/>
      <Unknown index="67" dependencies="" dependenciesKind=""/>
      <Unknown index="68" dependencies="" dependenciesKind=""/>
      <Unknown index="69" dependencies="" dependenciesKind=""/>
      <Unknown index="70" dependencies="" dependenciesKind=""/>
      <Unknown index="71" dependencies="" dependenciesKind=""/>
      <Unknown index="72" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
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
