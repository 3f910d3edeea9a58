<?xml version="1.0" encoding="UTF-8"?>
<!-- The SignalSourceC FMU: signal_source_model.c (the equations) and fmi2_signal_source.c (the FMI 2 wrapper) implement it; the value references and the guid are shared with them. The variables are those of the pythonfmu SignalSource (fmus/components/signal_source_fmu.py). -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="SignalSourceC"
  guid="{4debb9c9-d849-4a2d-a5db-edee91e5ee68}"
  description="Signal generator in C, the twin of SignalSource: constant, step, ramp, sine or square wave"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="SignalSourceC"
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
      <File name="signal_source_model.c"/>
      <File name="fmi2_signal_source.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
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
        <String variable="shape" allowed="constant step ramp sine square"/>
      </ParameterChecks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="shape" valueReference="0" description="constant | step | ramp | sine | square" causality="parameter" variability="fixed" initial="exact">
      <String start="step"/>
    </ScalarVariable>
    <ScalarVariable name="amplitude" valueReference="1" description="amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="offset" valueReference="2" description="value before start_time" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="start_time" valueReference="3" description="time the signal starts [s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="frequency" valueReference="4" description="frequency of sine and square [Hz]" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="phase" valueReference="5" description="phase of the sine [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="6" description="signal value" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
