/* What the hand-written FMI 3.0 test FMUs share (fmi3_test_fmu.h), and the FMI 3.0 functions an FMU does not
 * implement, each answering fmi3Error through test_unsupported (the instantiate functions other than
 * co-simulation: NULL). Those are weak symbols: an FMU compiled with this file defines the functions it supports
 * and these fill in the rest of fmi3FunctionTypes.h, so an importer that calls something else is caught. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3_test_fmu.h"

void test_log(void *fmu, fmi3Status status, const char *fmt, ...) {
    TestInstance *t = fmu;
    char text[512];
    va_list args;
    if (!t || !t->log || (!t->logging && status == fmi3OK)) return;
    va_start(args, fmt);
    vsnprintf(text, sizeof text, fmt, args);
    va_end(args);
    t->log(t->env, status, "logStatusError", text);
}

fmi3Status test_refuse(void *fmu, const char *what) {
    test_log(fmu, fmi3Error, "%s: %s", test_model.name, what);
    return fmi3Error;
}

fmi3Status test_unsupported(fmi3Instance fmu, const char *function) {
    test_log(fmu, fmi3Error, "%s: %s is not supported by this FMU", test_model.name, function);
    return fmi3Error;
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    (void)nCategories; (void)categories;
    ((TestInstance *)instance)->logging = loggingOn;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)instanceName; (void)resourcePath; (void)visible; (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables; (void)nRequiredIntermediateVariables; (void)intermediateUpdate;
    TestInstance *t;
    if (!instantiationToken || strcmp(instantiationToken, test_model.token) != 0) return NULL;
    if (!eventModeUsed != !test_model.event_mode) return NULL; /* Event Mode is either always or never used */
    t = calloc(1, test_model.size);
    if (!t) return NULL;
    t->log = logMessage;
    t->env = instanceEnvironment;
    t->logging = loggingOn;
    t->mode = INSTANTIATED;
    test_model.start(t);
    return t;
}

void fmi3FreeInstance(fmi3Instance instance) { free(instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    TestInstance *t = instance;
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    if (t->mode != INSTANTIATED) return test_unsupported(instance, "fmi3EnterInitializationMode outside Instantiated");
    t->start = t->time = startTime;
    t->mode = INITIALIZATION;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) { ((TestInstance *)instance)->mode = TERMINATED; return fmi3OK; }

/* An FMU state is a copy of the whole instance: neither test FMU's struct holds memory of its own, so a copy is
 * all there is to its state (the logger and environment copied back are the instance's own). */
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    void *copy = *FMUState ? *FMUState : malloc(test_model.size);
    if (!copy) return test_refuse(instance, "fmi3GetFMUState: out of memory");
    memcpy(copy, instance, test_model.size);
    *FMUState = copy;
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    if (!FMUState) return test_refuse(instance, "fmi3SetFMUState: no FMU state given");
    memcpy(instance, FMUState, test_model.size);
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    (void)instance;
    free(*FMUState);
    *FMUState = NULL;
    return fmi3OK;
}

#define WEAK __attribute__((weak))

WEAK fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference, fmi3Float64 activationTime) { return test_unsupported(instance, "fmi3ActivateModelPartition"); }
WEAK fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean* enterEventMode, fmi3Boolean* terminateSimulation) { return test_unsupported(instance, "fmi3CompletedIntegratorStep"); }
WEAK fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size, fmi3FMUState* FMUState) { return test_unsupported(instance, "fmi3DeserializeFMUState"); }
WEAK fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) { return test_unsupported(instance, "fmi3EnterConfigurationMode"); }
WEAK fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) { return test_unsupported(instance, "fmi3EnterContinuousTimeMode"); }
WEAK fmi3Status fmi3EnterEventMode(fmi3Instance instance) { return test_unsupported(instance, "fmi3EnterEventMode"); }
WEAK fmi3Status fmi3EnterStepMode(fmi3Instance instance) { return test_unsupported(instance, "fmi3EnterStepMode"); }
WEAK fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) { return test_unsupported(instance, "fmi3EvaluateDiscreteStates"); }
WEAK fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) { return test_unsupported(instance, "fmi3ExitConfigurationMode"); }
WEAK fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) { return test_unsupported(instance, "fmi3GetAdjointDerivative"); }
WEAK fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, size_t valueSizes[], fmi3Binary values[], size_t nValues) { return test_unsupported(instance, "fmi3GetBinary"); }
WEAK fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3Boolean values[], size_t nValues) { return test_unsupported(instance, "fmi3GetBoolean"); }
WEAK fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3Clock values[]) { return test_unsupported(instance, "fmi3GetClock"); }
WEAK fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[], size_t nContinuousStates) { return test_unsupported(instance, "fmi3GetContinuousStateDerivatives"); }
WEAK fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates) { return test_unsupported(instance, "fmi3GetContinuousStates"); }
WEAK fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) { return test_unsupported(instance, "fmi3GetDirectionalDerivative"); }
WEAK fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators) { return test_unsupported(instance, "fmi3GetEventIndicators"); }
WEAK fmi3Status fmi3GetFloat32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3Float32 values[], size_t nValues) { return test_unsupported(instance, "fmi3GetFloat32"); }
WEAK fmi3Status fmi3GetInt16(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3Int16 values[], size_t nValues) { return test_unsupported(instance, "fmi3GetInt16"); }
WEAK fmi3Status fmi3GetInt64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3Int64 values[], size_t nValues) { return test_unsupported(instance, "fmi3GetInt64"); }
WEAK fmi3Status fmi3GetInt8(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3Int8 values[], size_t nValues) { return test_unsupported(instance, "fmi3GetInt8"); }
WEAK fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]) { return test_unsupported(instance, "fmi3GetIntervalDecimal"); }
WEAK fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]) { return test_unsupported(instance, "fmi3GetIntervalFraction"); }
WEAK fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates) { return test_unsupported(instance, "fmi3GetNominalsOfContinuousStates"); }
WEAK fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t* nContinuousStates) { return test_unsupported(instance, "fmi3GetNumberOfContinuousStates"); }
WEAK fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t* nEventIndicators) { return test_unsupported(instance, "fmi3GetNumberOfEventIndicators"); }
WEAK fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference, size_t* nDependencies) { return test_unsupported(instance, "fmi3GetNumberOfVariableDependencies"); }
WEAK fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues) { return test_unsupported(instance, "fmi3GetOutputDerivatives"); }
WEAK fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3Float64 shifts[]) { return test_unsupported(instance, "fmi3GetShiftDecimal"); }
WEAK fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[]) { return test_unsupported(instance, "fmi3GetShiftFraction"); }
WEAK fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3String values[], size_t nValues) { return test_unsupported(instance, "fmi3GetString"); }
WEAK fmi3Status fmi3GetUInt16(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3UInt16 values[], size_t nValues) { return test_unsupported(instance, "fmi3GetUInt16"); }
WEAK fmi3Status fmi3GetUInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3UInt32 values[], size_t nValues) { return test_unsupported(instance, "fmi3GetUInt32"); }
WEAK fmi3Status fmi3GetUInt64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3UInt64 values[], size_t nValues) { return test_unsupported(instance, "fmi3GetUInt64"); }
WEAK fmi3Status fmi3GetUInt8(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3UInt8 values[], size_t nValues) { return test_unsupported(instance, "fmi3GetUInt8"); }
WEAK fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent, size_t elementIndicesOfDependent[], fmi3ValueReference independents[], size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[], size_t nDependencies) { return test_unsupported(instance, "fmi3GetVariableDependencies"); }
WEAK fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage) { return NULL; }
WEAK fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption) { return NULL; }
WEAK fmi3Status fmi3Reset(fmi3Instance instance) { return test_unsupported(instance, "fmi3Reset"); }
WEAK fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[], size_t size) { return test_unsupported(instance, "fmi3SerializeFMUState"); }
WEAK fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t* size) { return test_unsupported(instance, "fmi3SerializedFMUStateSize"); }
WEAK fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const size_t valueSizes[], const fmi3Binary values[], size_t nValues) { return test_unsupported(instance, "fmi3SetBinary"); }
WEAK fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3Boolean values[], size_t nValues) { return test_unsupported(instance, "fmi3SetBoolean"); }
WEAK fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3Clock values[]) { return test_unsupported(instance, "fmi3SetClock"); }
WEAK fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[], size_t nContinuousStates) { return test_unsupported(instance, "fmi3SetContinuousStates"); }
WEAK fmi3Status fmi3SetFloat32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3Float32 values[], size_t nValues) { return test_unsupported(instance, "fmi3SetFloat32"); }
WEAK fmi3Status fmi3SetInt16(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3Int16 values[], size_t nValues) { return test_unsupported(instance, "fmi3SetInt16"); }
WEAK fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3Int32 values[], size_t nValues) { return test_unsupported(instance, "fmi3SetInt32"); }
WEAK fmi3Status fmi3SetInt64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3Int64 values[], size_t nValues) { return test_unsupported(instance, "fmi3SetInt64"); }
WEAK fmi3Status fmi3SetInt8(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3Int8 values[], size_t nValues) { return test_unsupported(instance, "fmi3SetInt8"); }
WEAK fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3Float64 intervals[]) { return test_unsupported(instance, "fmi3SetIntervalDecimal"); }
WEAK fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) { return test_unsupported(instance, "fmi3SetIntervalFraction"); }
WEAK fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3Float64 shifts[]) { return test_unsupported(instance, "fmi3SetShiftDecimal"); }
WEAK fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) { return test_unsupported(instance, "fmi3SetShiftFraction"); }
WEAK fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3String values[], size_t nValues) { return test_unsupported(instance, "fmi3SetString"); }
WEAK fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) { return test_unsupported(instance, "fmi3SetTime"); }
WEAK fmi3Status fmi3SetUInt16(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3UInt16 values[], size_t nValues) { return test_unsupported(instance, "fmi3SetUInt16"); }
WEAK fmi3Status fmi3SetUInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3UInt32 values[], size_t nValues) { return test_unsupported(instance, "fmi3SetUInt32"); }
WEAK fmi3Status fmi3SetUInt64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3UInt64 values[], size_t nValues) { return test_unsupported(instance, "fmi3SetUInt64"); }
WEAK fmi3Status fmi3SetUInt8(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, const fmi3UInt8 values[], size_t nValues) { return test_unsupported(instance, "fmi3SetUInt8"); }
WEAK fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean* discreteStatesNeedUpdate, fmi3Boolean* terminateSimulation, fmi3Boolean* nominalsOfContinuousStatesChanged, fmi3Boolean* valuesOfContinuousStatesChanged, fmi3Boolean* nextEventTimeDefined, fmi3Float64* nextEventTime) { return test_unsupported(instance, "fmi3UpdateDiscreteStates"); }
