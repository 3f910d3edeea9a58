<?xml version="1.0" encoding="UTF-8"?>
<!-- The GainSumC FMU: gain_sum_model.c (the equations) and fmi2_gain_sum.c (the FMI 2 wrapper) implement it; the value references and the guid are shared with them. The variables are those of the pythonfmu GainSum (fmus/components/gain_sum_fmu.py). -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="GainSumC"
  guid="{ce2e1180-f772-4911-a246-d498a3812871}"
  description="Static gain and summing junction y = K u + c in C, the twin of GainSum (direct feedthrough)"
  generationTool="quadrotor-cosim"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="GainSumC"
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
      <File name="gain_sum_model.c"/>
      <File name="fmi2_gain_sum.c"/>
    </SourceFiles>
  </CoSimulation>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused parameters, values and calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="nu" valueReference="0" description="number of inputs (1..8)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="1" max="8"/>
    </ScalarVariable>
    <ScalarVariable name="ny" valueReference="1" description="number of outputs (1..8)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="1" max="8"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,1]" valueReference="2" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,2]" valueReference="3" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,3]" valueReference="4" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,4]" valueReference="5" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,5]" valueReference="6" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,6]" valueReference="7" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,7]" valueReference="8" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,8]" valueReference="9" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,1]" valueReference="10" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,2]" valueReference="11" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,3]" valueReference="12" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,4]" valueReference="13" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,5]" valueReference="14" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,6]" valueReference="15" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,7]" valueReference="16" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,8]" valueReference="17" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,1]" valueReference="18" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,2]" valueReference="19" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,3]" valueReference="20" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,4]" valueReference="21" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,5]" valueReference="22" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,6]" valueReference="23" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,7]" valueReference="24" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,8]" valueReference="25" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,1]" valueReference="26" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,2]" valueReference="27" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,3]" valueReference="28" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,4]" valueReference="29" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,5]" valueReference="30" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,6]" valueReference="31" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,7]" valueReference="32" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,8]" valueReference="33" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,1]" valueReference="34" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,2]" valueReference="35" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,3]" valueReference="36" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,4]" valueReference="37" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,5]" valueReference="38" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,6]" valueReference="39" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,7]" valueReference="40" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,8]" valueReference="41" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,1]" valueReference="42" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,2]" valueReference="43" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,3]" valueReference="44" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,4]" valueReference="45" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,5]" valueReference="46" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,6]" valueReference="47" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,7]" valueReference="48" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,8]" valueReference="49" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[7,1]" valueReference="50" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[7,2]" valueReference="51" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[7,3]" valueReference="52" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[7,4]" valueReference="53" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[7,5]" valueReference="54" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[7,6]" valueReference="55" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[7,7]" valueReference="56" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[7,8]" valueReference="57" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[8,1]" valueReference="58" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[8,2]" valueReference="59" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[8,3]" valueReference="60" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[8,4]" valueReference="61" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[8,5]" valueReference="62" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[8,6]" valueReference="63" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[8,7]" valueReference="64" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[8,8]" valueReference="65" description="gain matrix" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="c[1]" valueReference="66" description="bias vector" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="c[2]" valueReference="67" description="bias vector" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="c[3]" valueReference="68" description="bias vector" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="c[4]" valueReference="69" description="bias vector" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="c[5]" valueReference="70" description="bias vector" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="c[6]" valueReference="71" description="bias vector" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="c[7]" valueReference="72" description="bias vector" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="c[8]" valueReference="73" description="bias vector" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[1]" valueReference="74" description="input vector" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="75" description="input vector" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="76" description="input vector" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[4]" valueReference="77" description="input vector" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[5]" valueReference="78" description="input vector" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[6]" valueReference="79" description="input vector" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[7]" valueReference="80" description="input vector" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[8]" valueReference="81" description="input vector" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y[1]" valueReference="82" description="output vector" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[2]" valueReference="83" description="output vector" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[3]" valueReference="84" description="output vector" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[4]" valueReference="85" description="output vector" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[5]" valueReference="86" description="output vector" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[6]" valueReference="87" description="output vector" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[7]" valueReference="88" description="output vector" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y[8]" valueReference="89" description="output vector" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="83" dependencies="75 76 77 78 79 80 81 82" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="84" dependencies="75 76 77 78 79 80 81 82" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="85" dependencies="75 76 77 78 79 80 81 82" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="86" dependencies="75 76 77 78 79 80 81 82" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="87" dependencies="75 76 77 78 79 80 81 82" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="88" dependencies="75 76 77 78 79 80 81 82" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="89" dependencies="75 76 77 78 79 80 81 82" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="90" dependencies="75 76 77 78 79 80 81 82" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
