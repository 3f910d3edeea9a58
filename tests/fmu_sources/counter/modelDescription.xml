<?xml version="1.0" encoding="UTF-8"?>
<!-- The Counter test FMU: counter.c implements it; the value references and the guid are shared with it. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Counter"
  guid="{0b6e3c52-94a1-4f0d-8d27-3c5be2f61a77}"
  description="Test FMU: counts increment per step while enabled; asks to terminate (fmi2Discard, terminated) when count reaches stop_at"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Counter"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="false"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="false"
    providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="counter.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="the request to terminate"/>
    <Category name="logStatusError" description="errors"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="stop_at" valueReference="1" causality="parameter" variability="fixed"
      description="ask to terminate when count reaches this value (0: never)">
      <Integer start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="increment" valueReference="2" causality="input" variability="discrete"
      description="added to count at every step while enabled">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="enable" valueReference="3" causality="input" variability="discrete"
      description="count only while true">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="count" valueReference="4" causality="output" variability="discrete" initial="calculated"
      description="sum of the increments of the enabled steps">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="odd" valueReference="5" causality="output" variability="discrete" initial="calculated"
      description="count is odd">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="time" valueReference="6" causality="output" variability="continuous" initial="calculated"
      description="the communication point after the last step (the start time before it)">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
