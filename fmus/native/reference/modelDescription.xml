<?xml version="1.0" encoding="UTF-8"?>
<!-- The ReferenceC FMU: fmi2_reference.c (FMI 2) on the model in reference_model.c; the value references and the
     guid are shared with them. The variables are those of the pythonfmu Reference. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="ReferenceC"
  guid="{d52607b4-2b70-4a12-a1f1-cddb8b32c5e4}"
  description="Outer-loop reference in C, the twin of Reference: hover, line, triangle, polyline or circle, with height and yaw sinusoids"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="ReferenceC"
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
      <File name="reference_model.c"/>
      <File name="fmi2_reference.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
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
    <Unit name="rad/s2">
      <BaseUnit rad="1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused parameters, values and calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <VendorAnnotations>
    <Tool name="quadrotor-cosim">
      <ParameterChecks>
        <String variable="trajectory" allowed="hover line triangle polyline circle"/>
        <String variable="repeat" allowed="hold back_and_forth loop"/>
        <ExclusiveMin variable="radius"/>
      </ParameterChecks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="trajectory" valueReference="0" description="hover | line | triangle | polyline | circle; tunable: a new trajectory starts at the switch" causality="parameter" variability="tunable" initial="exact">
      <String start="hover"/>
    </ScalarVariable>
    <ScalarVariable name="point[1]" valueReference="1" description="hover point / line start [m] (NED); tunable" causality="parameter" variability="tunable" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="point[2]" valueReference="2" description="hover point / line start [m] (NED); tunable" causality="parameter" variability="tunable" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="point[3]" valueReference="3" description="hover point / line start [m] (NED); tunable" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1.2" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="end_point[1]" valueReference="4" description="line end point [m] (NED)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="end_point[2]" valueReference="5" description="line end point [m] (NED)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="end_point[3]" valueReference="6" description="line end point [m] (NED)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.2" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[1,1]" valueReference="7" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[1,2]" valueReference="8" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[1,3]" valueReference="9" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.2" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[2,1]" valueReference="10" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.5" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[2,2]" valueReference="11" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[2,3]" valueReference="12" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.2" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[3,1]" valueReference="13" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.5" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[3,2]" valueReference="14" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.5" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[3,3]" valueReference="15" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.2" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[4,1]" valueReference="16" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[4,2]" valueReference="17" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[4,3]" valueReference="18" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[5,1]" valueReference="19" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[5,2]" valueReference="20" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[5,3]" valueReference="21" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[6,1]" valueReference="22" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[6,2]" valueReference="23" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[6,3]" valueReference="24" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[7,1]" valueReference="25" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[7,2]" valueReference="26" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[7,3]" valueReference="27" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[8,1]" valueReference="28" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[8,2]" valueReference="29" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vertices[8,3]" valueReference="30" description="polyline vertices [i, j]: vertex i, coordinate j [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="n_vertices" valueReference="31" description="number of vertices used (2..8; 3 for triangle)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="3" min="2" max="8"/>
    </ScalarVariable>
    <ScalarVariable name="speed" valueReference="32" description="speed along line, polyline and circle [m/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" unit="m/s" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="repeat" valueReference="33" description="after the last vertex: hold | back_and_forth | loop" causality="parameter" variability="fixed" initial="exact">
      <String start="loop"/>
    </ScalarVariable>
    <ScalarVariable name="radius" valueReference="34" description="circle radius [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="center[1]" valueReference="35" description="circle centre [m] (NED)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="center[2]" valueReference="36" description="circle centre [m] (NED)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="center[3]" valueReference="37" description="circle centre [m] (NED)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.2" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="phase0" valueReference="38" description="circle start angle from n1 [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="direction" valueReference="39" description="circle direction: +1 from n1 towards n2, -1 the other way" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="-1" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="start_time" valueReference="40" description="the reference holds its first point before this time [s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="height_amplitude" valueReference="41" description="amplitude of the sinusoid added to p3 [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="height_omega" valueReference="42" description="angular frequency of the height sinusoid [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="yaw" valueReference="43" description="constant yaw reference (offset of the yaw sinusoid) [rad]; tunable" causality="parameter" variability="tunable" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="yaw_amplitude" valueReference="44" description="amplitude of the yaw sinusoid [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="yaw_omega" valueReference="45" description="angular frequency of the yaw sinusoid [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[1]" valueReference="46" description="reference position [m] (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[2]" valueReference="47" description="reference position [m] (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[3]" valueReference="48" description="reference position [m] (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[1]" valueReference="49" description="reference velocity [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[2]" valueReference="50" description="reference velocity [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[3]" valueReference="51" description="reference velocity [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[1]" valueReference="52" description="reference acceleration [m/s^2] (zero on polyline edges)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[2]" valueReference="53" description="reference acceleration [m/s^2] (zero on polyline edges)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[3]" valueReference="54" description="reference acceleration [m/s^2] (zero on polyline edges)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="psi_d" valueReference="55" description="reference yaw [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="psi_d_dot" valueReference="56" description="reference yaw rate [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="psi_d_ddot" valueReference="57" description="reference yaw acceleration [rad/s^2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="47" dependencies="" dependenciesKind=""/>
      <Unknown index="48" dependencies="" dependenciesKind=""/>
      <Unknown index="49" dependencies="" dependenciesKind=""/>
      <Unknown index="50" dependencies="" dependenciesKind=""/>
      <Unknown index="51" dependencies="" dependenciesKind=""/>
      <Unknown index="52" dependencies="" dependenciesKind=""/>
      <Unknown index="53" dependencies="" dependenciesKind=""/>
      <Unknown index="54" dependencies="" dependenciesKind=""/>
      <Unknown index="55" dependencies="" dependenciesKind=""/>
      <Unknown index="56" dependencies="" dependenciesKind=""/>
      <Unknown index="57" dependencies="" dependenciesKind=""/>
      <Unknown index="58" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="47"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
