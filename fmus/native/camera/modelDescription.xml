<?xml version="1.0" encoding="UTF-8"?>
<!-- The CameraC FMU: fmi2_camera.c (FMI 2) on the model in camera_model.c; the value references and the
     guid are shared with them. The variables are those of the pythonfmu Camera. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="CameraC"
  guid="{fb0fabf3-6b6a-40ba-a200-76f6a43bf817}"
  description="Downward perspective camera in C, the twin of Camera: projection (2.10), virtual image plane (2.14), image moments (2.16), features q (2.17), alpha (thesis Section 2.1.3)"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="CameraC"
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
      <File name="camera_model.c"/>
      <File name="fmi2_camera.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="px"/>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused parameters, values and calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.02"/>
  <VendorAnnotations>
    <Tool name="quadrotor-cosim">
      <ParameterChecks>
        <String variable="desired_mode" allowed="image pose"/>
        <ExclusiveMin variable="focal_length"/>
        <ExclusiveMin variable="pixel_ratio"/>
        <ExclusiveMin variable="image_size"/>
      </ParameterChecks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="n_points" valueReference="0" description="number of target points used (rows of points), 2..8" causality="parameter" variability="fixed" initial="exact">
      <Integer start="4" min="2" max="8"/>
    </ScalarVariable>
    <ScalarVariable name="points[1,1]" valueReference="1" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[1,2]" valueReference="2" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.1" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[1,3]" valueReference="3" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[2,1]" valueReference="4" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[2,2]" valueReference="5" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[2,3]" valueReference="6" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[3,1]" valueReference="7" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.3" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[3,2]" valueReference="8" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[3,3]" valueReference="9" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[4,1]" valueReference="10" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.4" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[4,2]" valueReference="11" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.4" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[4,3]" valueReference="12" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[5,1]" valueReference="13" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[5,2]" valueReference="14" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[5,3]" valueReference="15" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[6,1]" valueReference="16" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[6,2]" valueReference="17" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[6,3]" valueReference="18" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[7,1]" valueReference="19" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[7,2]" valueReference="20" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[7,3]" valueReference="21" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[8,1]" valueReference="22" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[8,2]" valueReference="23" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="points[8,3]" valueReference="24" description="target points in N [m] (NED, one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="desired_mode" valueReference="25" description="image: desired_image rows | pose: desired_p, desired_psi" causality="parameter" variability="fixed" initial="exact">
      <String start="image"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[1,1]" valueReference="26" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[1,2]" valueReference="27" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.1" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[2,1]" valueReference="28" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[2,2]" valueReference="29" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[3,1]" valueReference="30" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.3" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[3,2]" valueReference="31" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[4,1]" valueReference="32" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.4" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[4,2]" valueReference="33" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.4" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[5,1]" valueReference="34" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[5,2]" valueReference="35" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[6,1]" valueReference="36" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[6,2]" valueReference="37" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[7,1]" valueReference="38" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[7,2]" valueReference="39" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[8,1]" valueReference="40" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_image[8,2]" valueReference="41" description="desired normalized virtual-plane positions y^v / f (one row per point; default Section 4.5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="desired_p[1]" valueReference="42" description="desired camera position in N [m] (desired_mode pose; level attitude)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="desired_p[2]" valueReference="43" description="desired camera position in N [m] (desired_mode pose; level attitude)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="desired_p[3]" valueReference="44" description="desired camera position in N [m] (desired_mode pose; level attitude)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="desired_psi" valueReference="45" description="desired yaw [rad] (desired_mode pose)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="focal_length" valueReference="46" description="focal length f [px] (2.10)" causality="parameter" variability="fixed" initial="exact">
      <Real start="208" unit="px" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="principal_point[1]" valueReference="47" description="principal point c_u, c_v [px] (2.10)" causality="parameter" variability="fixed" initial="exact">
      <Real start="160" unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="principal_point[2]" valueReference="48" description="principal point c_u, c_v [px] (2.10)" causality="parameter" variability="fixed" initial="exact">
      <Real start="100" unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="pixel_ratio" valueReference="49" description="ratio of pixel dimensions alpha: u = c_u + alpha y1 (2.10)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="image_size[1]" valueReference="50" description="image width (u), height (v) [px]; Pixy 320 x 200" causality="parameter" variability="fixed" initial="exact">
      <Real start="320" unit="px" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="image_size[2]" valueReference="51" description="image width (u), height (v) [px]; Pixy 320 x 200" causality="parameter" variability="fixed" initial="exact">
      <Real start="200" unit="px" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="camera_offset[1]" valueReference="52" description="p_b^c: camera position in the body frame [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="camera_offset[2]" valueReference="53" description="p_b^c: camera position in the body frame [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="camera_offset[3]" valueReference="54" description="p_b^c: camera position in the body frame [m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="camera_rotation[1,1]" valueReference="55" description="R_b^c: rotation from body to camera frame" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="camera_rotation[1,2]" valueReference="56" description="R_b^c: rotation from body to camera frame" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="camera_rotation[1,3]" valueReference="57" description="R_b^c: rotation from body to camera frame" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="camera_rotation[2,1]" valueReference="58" description="R_b^c: rotation from body to camera frame" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="camera_rotation[2,2]" valueReference="59" description="R_b^c: rotation from body to camera frame" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="camera_rotation[2,3]" valueReference="60" description="R_b^c: rotation from body to camera frame" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="camera_rotation[3,1]" valueReference="61" description="R_b^c: rotation from body to camera frame" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="camera_rotation[3,2]" valueReference="62" description="R_b^c: rotation from body to camera frame" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="camera_rotation[3,3]" valueReference="63" description="R_b^c: rotation from body to camera frame" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="interaction_depth" valueReference="64" description="depth used in L (2.11) [m]; 0 = true depth p_o3^c" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="pixel_noise" valueReference="65" description="standard deviation of the pixel noise on u and v [px]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="px" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="66" description="seed of the pixel noise (numpy default_rng)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="p[1]" valueReference="67" description="vehicle position in N [m] (plant p)" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="68" description="vehicle position in N [m] (plant p)" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="69" description="vehicle position in N [m] (plant p)" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="eta[1]" valueReference="70" description="vehicle roll, pitch, yaw [rad] (plant eta)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[2]" valueReference="71" description="vehicle roll, pitch, yaw [rad] (plant eta)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eta[3]" valueReference="72" description="vehicle roll, pitch, yaw [rad] (plant eta)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="73" description="image-moment features q (2.17) (held when not valid)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="74" description="image-moment features q (2.17) (held when not valid)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="75" description="image-moment features q (2.17) (held when not valid)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="alpha" valueReference="76" description="object orientation alpha [rad] (held when not valid)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="features_valid" valueReference="77" description="1: all points visible, q and alpha valid; 0: held" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="n_visible" valueReference="78" description="number of points inside the image" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="u[1]" valueReference="79" description="pixel coordinate u of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="80" description="pixel coordinate u of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="81" description="pixel coordinate u of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="u[4]" valueReference="82" description="pixel coordinate u of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="u[5]" valueReference="83" description="pixel coordinate u of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="u[6]" valueReference="84" description="pixel coordinate u of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="u[7]" valueReference="85" description="pixel coordinate u of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="u[8]" valueReference="86" description="pixel coordinate u of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="v[1]" valueReference="87" description="pixel coordinate v of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="v[2]" valueReference="88" description="pixel coordinate v of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="v[3]" valueReference="89" description="pixel coordinate v of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="v[4]" valueReference="90" description="pixel coordinate v of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="v[5]" valueReference="91" description="pixel coordinate v of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="v[6]" valueReference="92" description="pixel coordinate v of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="v[7]" valueReference="93" description="pixel coordinate v of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="v[8]" valueReference="94" description="pixel coordinate v of each point [px]" causality="output" variability="continuous" initial="calculated">
      <Real unit="px"/>
    </ScalarVariable>
    <ScalarVariable name="yv1[1]" valueReference="95" description="normalized virtual-plane coordinate y1^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv1[2]" valueReference="96" description="normalized virtual-plane coordinate y1^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv1[3]" valueReference="97" description="normalized virtual-plane coordinate y1^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv1[4]" valueReference="98" description="normalized virtual-plane coordinate y1^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv1[5]" valueReference="99" description="normalized virtual-plane coordinate y1^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv1[6]" valueReference="100" description="normalized virtual-plane coordinate y1^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv1[7]" valueReference="101" description="normalized virtual-plane coordinate y1^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv1[8]" valueReference="102" description="normalized virtual-plane coordinate y1^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv2[1]" valueReference="103" description="normalized virtual-plane coordinate y2^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv2[2]" valueReference="104" description="normalized virtual-plane coordinate y2^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv2[3]" valueReference="105" description="normalized virtual-plane coordinate y2^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv2[4]" valueReference="106" description="normalized virtual-plane coordinate y2^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv2[5]" valueReference="107" description="normalized virtual-plane coordinate y2^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv2[6]" valueReference="108" description="normalized virtual-plane coordinate y2^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv2[7]" valueReference="109" description="normalized virtual-plane coordinate y2^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="yv2[8]" valueReference="110" description="normalized virtual-plane coordinate y2^v / f (2.14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="visible[1]" valueReference="111" description="1: point inside the image, 0: outside or unused" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="visible[2]" valueReference="112" description="1: point inside the image, 0: outside or unused" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="visible[3]" valueReference="113" description="1: point inside the image, 0: outside or unused" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="visible[4]" valueReference="114" description="1: point inside the image, 0: outside or unused" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="visible[5]" valueReference="115" description="1: point inside the image, 0: outside or unused" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="visible[6]" valueReference="116" description="1: point inside the image, 0: outside or unused" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="visible[7]" valueReference="117" description="1: point inside the image, 0: outside or unused" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="visible[8]" valueReference="118" description="1: point inside the image, 0: outside or unused" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="q_star[1]" valueReference="119" description="desired features q*" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_star[2]" valueReference="120" description="desired features q*" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_star[3]" valueReference="121" description="desired features q*" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_star" valueReference="122" description="desired orientation alpha* [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="z_star" valueReference="123" description="desired depth z* [m] (0 when unknown: desired_mode image)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="L[1]" valueReference="124" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[2]" valueReference="125" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[3]" valueReference="126" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[4]" valueReference="127" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[5]" valueReference="128" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[6]" valueReference="129" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[7]" valueReference="130" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[8]" valueReference="131" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[9]" valueReference="132" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[10]" valueReference="133" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[11]" valueReference="134" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[12]" valueReference="135" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[13]" valueReference="136" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[14]" valueReference="137" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[15]" valueReference="138" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[16]" valueReference="139" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[17]" valueReference="140" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[18]" valueReference="141" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[19]" valueReference="142" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[20]" valueReference="143" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[21]" valueReference="144" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[22]" valueReference="145" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[23]" valueReference="146" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[24]" valueReference="147" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[25]" valueReference="148" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[26]" valueReference="149" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[27]" valueReference="150" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[28]" valueReference="151" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[29]" valueReference="152" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[30]" valueReference="153" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[31]" valueReference="154" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[32]" valueReference="155" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[33]" valueReference="156" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[34]" valueReference="157" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[35]" valueReference="158" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[36]" valueReference="159" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[37]" valueReference="160" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[38]" valueReference="161" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[39]" valueReference="162" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[40]" valueReference="163" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[41]" valueReference="164" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[42]" valueReference="165" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[43]" valueReference="166" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[44]" valueReference="167" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[45]" valueReference="168" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[46]" valueReference="169" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[47]" valueReference="170" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[48]" valueReference="171" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[49]" valueReference="172" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[50]" valueReference="173" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[51]" valueReference="174" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[52]" valueReference="175" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[53]" valueReference="176" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[54]" valueReference="177" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[55]" valueReference="178" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[56]" valueReference="179" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[57]" valueReference="180" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[58]" valueReference="181" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[59]" valueReference="182" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[60]" valueReference="183" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[61]" valueReference="184" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[62]" valueReference="185" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[63]" valueReference="186" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[64]" valueReference="187" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[65]" valueReference="188" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[66]" valueReference="189" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[67]" valueReference="190" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[68]" valueReference="191" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[69]" valueReference="192" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[70]" valueReference="193" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[71]" valueReference="194" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[72]" valueReference="195" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[73]" valueReference="196" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[74]" valueReference="197" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[75]" valueReference="198" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[76]" valueReference="199" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[77]" valueReference="200" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[78]" valueReference="201" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[79]" valueReference="202" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[80]" valueReference="203" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[81]" valueReference="204" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[82]" valueReference="205" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[83]" valueReference="206" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[84]" valueReference="207" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[85]" valueReference="208" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[86]" valueReference="209" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[87]" valueReference="210" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[88]" valueReference="211" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[89]" valueReference="212" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[90]" valueReference="213" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[91]" valueReference="214" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[92]" valueReference="215" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[93]" valueReference="216" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[94]" valueReference="217" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[95]" valueReference="218" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="L[96]" valueReference="219" description="interaction matrix (2.11), 16 x 6 row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="74" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="75" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="76" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="77" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="78" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="79" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="80" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="81" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="82" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="83" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="84" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="85" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="86" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="87" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="88" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="89" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="90" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="91" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="92" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="93" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="94" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="95" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="96" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="97" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="98" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="99" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="100" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="101" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="102" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="103" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="104" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="105" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="106" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="107" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="108" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="109" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="110" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="111" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="112" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="113" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="114" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="115" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="116" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="117" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="118" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="119" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="120" dependencies="" dependenciesKind=""/>
      <Unknown index="121" dependencies="" dependenciesKind=""/>
      <Unknown index="122" dependencies="" dependenciesKind=""/>
      <Unknown index="123" dependencies="" dependenciesKind=""/>
      <Unknown index="124" dependencies="" dependenciesKind=""/>
      <Unknown index="125" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="126" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="127" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="128" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="129" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="130" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="131" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="132" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="133" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="134" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="135" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="136" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="137" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="138" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="139" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="140" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="141" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="142" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="143" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="144" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="145" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="146" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="147" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="148" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="149" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="150" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="151" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="152" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="153" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="154" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="155" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="156" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="157" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="158" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="159" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="160" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="161" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="162" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="163" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="164" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="165" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="166" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="167" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="168" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="169" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="170" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="171" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="172" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="173" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="174" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="175" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="176" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="177" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="178" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="179" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="180" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="181" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="182" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="183" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="184" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="185" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="186" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="187" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="188" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="189" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="190" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="191" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="192" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="193" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="194" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="195" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="196" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="197" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="198" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="199" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="200" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="201" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="202" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="203" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="204" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="205" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="206" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="207" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="208" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="209" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="210" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="211" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="212" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="213" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="214" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="215" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="216" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="217" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="218" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="219" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="220" dependencies="68 69 70 71 72 73" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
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
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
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
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
      <Unknown index="154"/>
      <Unknown index="155"/>
      <Unknown index="156"/>
      <Unknown index="157"/>
      <Unknown index="158"/>
      <Unknown index="159"/>
      <Unknown index="160"/>
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
      <Unknown index="168"/>
      <Unknown index="169"/>
      <Unknown index="170"/>
      <Unknown index="171"/>
      <Unknown index="172"/>
      <Unknown index="173"/>
      <Unknown index="174"/>
      <Unknown index="175"/>
      <Unknown index="176"/>
      <Unknown index="177"/>
      <Unknown index="178"/>
      <Unknown index="179"/>
      <Unknown index="180"/>
      <Unknown index="181"/>
      <Unknown index="182"/>
      <Unknown index="183"/>
      <Unknown index="184"/>
      <Unknown index="185"/>
      <Unknown index="186"/>
      <Unknown index="187"/>
      <Unknown index="188"/>
      <Unknown index="189"/>
      <Unknown index="190"/>
      <Unknown index="191"/>
      <Unknown index="192"/>
      <Unknown index="193"/>
      <Unknown index="194"/>
      <Unknown index="195"/>
      <Unknown index="196"/>
      <Unknown index="197"/>
      <Unknown index="198"/>
      <Unknown index="199"/>
      <Unknown index="200"/>
      <Unknown index="201"/>
      <Unknown index="202"/>
      <Unknown index="203"/>
      <Unknown index="204"/>
      <Unknown index="205"/>
      <Unknown index="206"/>
      <Unknown index="207"/>
      <Unknown index="208"/>
      <Unknown index="209"/>
      <Unknown index="210"/>
      <Unknown index="211"/>
      <Unknown index="212"/>
      <Unknown index="213"/>
      <Unknown index="214"/>
      <Unknown index="215"/>
      <Unknown index="216"/>
      <Unknown index="217"/>
      <Unknown index="218"/>
      <Unknown index="219"/>
      <Unknown index="220"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
