<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="SampledPI3"
  instantiationToken="{8d2b6f40-3c1e-4a57-9b0d-5e7f6a1c2b3d}"
  description="A discrete PI controller on a 50 Hz periodic input clock, with a 25 Hz output clock, written by hand in C (sampler.c)"
  generationTool="quadrotor-cosim tests"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="SampledPI3"
    canHandleVariableCommunicationStepSize="true"
    hasEventMode="true"
    canGetAndSetFMUState="true"/>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused values and calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Clock name="tick" valueReference="1" causality="input" intervalVariability="constant" intervalDecimal="0.02"/>
    <Float64 name="kp" valueReference="2" causality="parameter" variability="fixed" start="2"/>
    <Float64 name="ki" valueReference="3" causality="parameter" variability="fixed" start="5"/>
    <Float64 name="period" valueReference="4" causality="parameter" variability="fixed" start="0.02" min="0"/>
    <Float64 name="u" valueReference="5" causality="input" variability="continuous" start="0"/>
    <Float64 name="r" valueReference="6" causality="input" variability="discrete" clocks="1" start="1"/>
    <Float64 name="y" valueReference="7" causality="output" variability="discrete" clocks="1" initial="calculated"/>
    <Int32 name="ticks" valueReference="8" causality="output" variability="discrete" clocks="1" initial="calculated"/>
    <Float64 name="z" valueReference="9" causality="output" variability="continuous" initial="calculated"/>
    <Binary name="tag" valueReference="10" causality="parameter" variability="fixed">
      <Start value="0a0b0c"/>
    </Binary>
    <Int32 name="tag_sum" valueReference="11" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="shift" valueReference="12" causality="parameter" variability="fixed" start="0"/>
    <Clock name="slow" valueReference="13" causality="output" intervalVariability="constant" intervalDecimal="0.04"
      shiftDecimal="0.04"/>
    <Int32 name="slow_ticks" valueReference="14" causality="output" variability="discrete" clocks="13"
      initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <InitialUnknown valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="13" dependencies=""/>
    <InitialUnknown valueReference="11" dependencies="10"/>
  </ModelStructure>
</fmiModelDescription>
