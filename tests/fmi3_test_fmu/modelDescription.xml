<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Oscillator3"
  instantiationToken="{5f0c7a52-9d3e-4b8a-a6f1-0e2b3c4d5e6f}"
  description="A damped second-order system with an array state, written by hand in C (oscillator.c)"
  generationTool="quadrotor-cosim tests"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="Oscillator3"
    canHandleVariableCommunicationStepSize="true"
    hasEventMode="false"/>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused values and calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="omega" valueReference="1" causality="parameter" variability="fixed" start="2" min="0"/>
    <Float64 name="zeta" valueReference="2" causality="parameter" variability="fixed" start="0.3" min="0" max="10"/>
    <Float64 name="x0" valueReference="3" causality="parameter" variability="fixed" start="1 0">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="u" valueReference="4" causality="input" variability="continuous" start="0 0">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="x" valueReference="5" causality="output" variability="continuous" initial="calculated">
      <Dimension start="2"/>
    </Float64>
    <Int32 name="steps" valueReference="6" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="rising" valueReference="7" causality="output" variability="discrete" initial="calculated"/>
    <Float32 name="f" valueReference="8" causality="input" variability="continuous" start="0"/>
    <Int32 name="stop_after" valueReference="9" causality="parameter" variability="fixed" start="0" min="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="" />
    <Output valueReference="6" dependencies="" />
    <Output valueReference="7" dependencies="" />
    <InitialUnknown valueReference="5" dependencies="3"/>
    <InitialUnknown valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="7" dependencies="3"/>
  </ModelStructure>
</fmiModelDescription>
