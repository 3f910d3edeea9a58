<?xml version="1.0" encoding="UTF-8"?>
<!-- The FMI 3.0 GainSumC (issue 22, groundwork): gain_sum_model.c (the equations) and fmi3_gain_sum.c (the FMI 3
     wrapper, on fmus/native/common/qcs_fmi3_twin.h) implement it, with the variables of the FMI 2 GainSumC
     (modelDescription.xml) as FMI 3 arrays: K[8,8], c[8], u[8], y[8] at the value references of their first
     elements there. The instantiation token is the FMI 2 guid. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="GainSumC"
  instantiationToken="{ce2e1180-f772-4911-a246-d498a3812871}"
  description="Static gain and summing junction y = K u + c in C, the twin of GainSum (direct feedthrough), FMI 3.0"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="GainSumC"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="false"
    providesAdjointDerivatives="false"
    providesPerElementDependencies="false"
    canHandleVariableCommunicationStepSize="true"
    maxOutputDerivativeOrder="0"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="false"
    canReturnEarlyAfterIntermediateUpdate="false"
    hasEventMode="false"
    providesEvaluateDiscreteStates="false"/>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused parameters, values and calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="90" causality="independent" variability="continuous" description="simulation time"/>
    <Int32 name="nu" valueReference="0" description="number of inputs (1..8)" causality="parameter" variability="fixed" start="1" min="1" max="8"/>
    <Int32 name="ny" valueReference="1" description="number of outputs (1..8)" causality="parameter" variability="fixed" start="1" min="1" max="8"/>
    <Float64 name="K" valueReference="2" description="gain matrix" causality="parameter" variability="fixed" start="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="8"/>
      <Dimension start="8"/>
    </Float64>
    <Float64 name="c" valueReference="66" description="bias vector" causality="parameter" variability="fixed" start="0 0 0 0 0 0 0 0">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="u" valueReference="74" description="input vector" causality="input" variability="continuous" start="0 0 0 0 0 0 0 0">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="y" valueReference="82" description="output vector" causality="output" variability="continuous">
      <Dimension start="8"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="82" dependencies="74" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="82" dependencies="0 1 2 66 74"/>
  </ModelStructure>
</fmiModelDescription>
