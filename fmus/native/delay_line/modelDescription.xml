<?xml version="1.0" encoding="UTF-8"?>
<!-- The DelayLine FMU: delay_line_model.c implements it, fmi2_delay_line.c wraps it (fmi3_delay_line.c for FMI 3.0); the value
     references and the guid are shared with them. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="DelayLine"
  guid="{5f0c2a8e-7d1b-4c3e-9a61-d1e7a0b4c916}"
  description="Delays up to 16 Real signals by a multiple of the step size, exactly on the step grid: y(t_(k+1)) = u_(k+1-d), d = delay / step; no direct feedthrough"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="DelayLine"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="false"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="false"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="fmi2_delay_line.c"/>
      <File name="delay_line_model.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused values, step sizes and calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="n" valueReference="1" causality="parameter" variability="fixed"
      description="number of signals delayed: u[1..n] to y[1..n] (the other outputs are 0)">
      <Integer start="1" min="1" max="16"/>
    </ScalarVariable>
    <ScalarVariable name="delay" valueReference="3" causality="parameter" variability="fixed"
      description="delay: a positive multiple of the step size (the first step fixes the grid)">
      <Real unit="s" start="0.1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="hold_first_sample" valueReference="2" causality="parameter" variability="fixed"
      description="until the first delayed sample arrives, output the first input (true) or initial[i] (false)">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="initial[1]" valueReference="101" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[2]" valueReference="102" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[3]" valueReference="103" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[4]" valueReference="104" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[5]" valueReference="105" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[6]" valueReference="106" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[7]" valueReference="107" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[8]" valueReference="108" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[9]" valueReference="109" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[10]" valueReference="110" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[11]" valueReference="111" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[12]" valueReference="112" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[13]" valueReference="113" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[14]" valueReference="114" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[15]" valueReference="115" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial[16]" valueReference="116" causality="parameter" variability="fixed"
      description="y[i] until the first delayed sample arrives, when hold_first_sample is false">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[1]" valueReference="201" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="202" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="203" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[4]" valueReference="204" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[5]" valueReference="205" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[6]" valueReference="206" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[7]" valueReference="207" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[8]" valueReference="208" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[9]" valueReference="209" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[10]" valueReference="210" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[11]" valueReference="211" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[12]" valueReference="212" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[13]" valueReference="213" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[14]" valueReference="214" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[15]" valueReference="215" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[16]" valueReference="216" causality="input" variability="continuous"
      description="signal i in">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y[1]" valueReference="301" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[2]" valueReference="302" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[3]" valueReference="303" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[4]" valueReference="304" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[5]" valueReference="305" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[6]" valueReference="306" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[7]" valueReference="307" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[8]" valueReference="308" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[9]" valueReference="309" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[10]" valueReference="310" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[11]" valueReference="311" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[12]" valueReference="312" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[13]" valueReference="313" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[14]" valueReference="314" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[15]" valueReference="315" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[16]" valueReference="316" causality="output" variability="continuous" initial="calculated"
      description="signal i delayed: u[i] of delay seconds earlier">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="36" dependencies="1 3 4 20"/>
      <Unknown index="37" dependencies="1 3 5 21"/>
      <Unknown index="38" dependencies="1 3 6 22"/>
      <Unknown index="39" dependencies="1 3 7 23"/>
      <Unknown index="40" dependencies="1 3 8 24"/>
      <Unknown index="41" dependencies="1 3 9 25"/>
      <Unknown index="42" dependencies="1 3 10 26"/>
      <Unknown index="43" dependencies="1 3 11 27"/>
      <Unknown index="44" dependencies="1 3 12 28"/>
      <Unknown index="45" dependencies="1 3 13 29"/>
      <Unknown index="46" dependencies="1 3 14 30"/>
      <Unknown index="47" dependencies="1 3 15 31"/>
      <Unknown index="48" dependencies="1 3 16 32"/>
      <Unknown index="49" dependencies="1 3 17 33"/>
      <Unknown index="50" dependencies="1 3 18 34"/>
      <Unknown index="51" dependencies="1 3 19 35"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
