/* FMI 3.0 layer (Model Exchange and Co-Simulation) over fmi_common.c.
 *
 * The whole FMU is this one translation unit: the generic parts are included below with internal
 * linkage, so only the fmi3* functions are external symbols (internal.h). */
#include "stiffness_table.c"
#include "model.c"
#include "fmi_common.c"

#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "fmi_common.h"

#define INST ((Instance *)instance)
#define CHECK_INSTANCE(fn)                                                                             \
    if (!instance) return fmi3Error;                                                                   \
    if (INST->mode == MODE_ERROR) {                                                                    \
        inst_log(INST, ST_ERROR, "logStatusError", "%s: the instance is in the error state", fn);      \
        return fmi3Error;                                                                              \
    }

typedef struct {
    fmi3LogMessageCallback log;
} Callbacks3;

static void logger3(Instance *c, Status st, const char *category, const char *message) {
    const Callbacks3 *cb = c->callbacks;
    if (cb && cb->log) cb->log(c->env, (fmi3Status)st, category, message);
}

static fmi3Status st3(Status s) { return (fmi3Status)s; }

static fmi3Instance instantiate(fmi3String instanceName, fmi3String token, fmi3String resourcePath, int cosim,
                                fmi3Boolean loggingOn, fmi3InstanceEnvironment env, fmi3LogMessageCallback log) {
    Callbacks3 cb3 = {log}, *cb = &cb3;
    Instance tmp = {0};
    tmp.name = (char *)(instanceName ? instanceName : "itvms");
    tmp.callbacks = cb;
    tmp.env = env;
    tmp.log = logger3;
    if (!token || strcmp(token, MODEL_GUID) != 0) {
        inst_log(&tmp, ST_ERROR, "logStatusError", "fmi3Instantiate: instantiationToken %s does not match %s",
                 token ? token : "(null)", MODEL_GUID);
        return NULL;
    }
    Instance *c = inst_new(instanceName, resourcePath, cosim, logger3, env, cb, sizeof *cb, loggingOn);
    if (!c) inst_log(&tmp, ST_ERROR, "logStatusError", "%s", "fmi3Instantiate: out of memory");
    return c;
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    (void)nCategories, (void)categories;
    if (!instance) return fmi3Error;
    INST->logging_on = loggingOn;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)visible;
    return instantiate(instanceName, instantiationToken, resourcePath, 0, loggingOn, instanceEnvironment,
                       logMessage);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)visible, (void)eventModeUsed, (void)earlyReturnAllowed, (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables, (void)intermediateUpdate;
    return instantiate(instanceName, instantiationToken, resourcePath, 1, loggingOn, instanceEnvironment,
                       logMessage);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                   "Scheduled Execution is not supported by this FMU");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) {
    if (!instance) return;
    inst_free(INST);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    CHECK_INSTANCE("fmi3EnterInitializationMode");
    if (INST->mode != MODE_INSTANTIATED)
        return st3(inst_unsupported(INST, "fmi3EnterInitializationMode in this state"));
    if (!isfinite(startTime)) return st3(inst_unsupported(INST, "fmi3EnterInitializationMode with a non-finite start time"));
    INST->s.time = startTime;
    return st3(inst_enter_init(INST));
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    CHECK_INSTANCE("fmi3ExitInitializationMode");
    return st3(inst_exit_init(INST));
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    CHECK_INSTANCE("fmi3EnterEventMode");
    if (INST->cosim || (INST->mode != MODE_CONTINUOUS && INST->mode != MODE_EVENT))
        return st3(inst_unsupported(INST, "fmi3EnterEventMode outside Continuous-Time Mode (CS has no Event Mode)"));
    INST->mode = MODE_EVENT;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    if (!instance) return fmi3Error;
    INST->mode = MODE_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    if (!instance) return fmi3Error;
    inst_reset(INST);
    return fmi3OK;
}

/* ------------------------------------------------------------------------- variables */

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
    CHECK_INSTANCE("fmi3GetFloat64");
    if (nValues != nValueReferences) return st3(inst_unsupported(INST, "fmi3GetFloat64 with array variables"));
    return st3(inst_get_real(INST, valueReferences, nValueReferences, values));
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
    CHECK_INSTANCE("fmi3SetFloat64");
    if (nValues != nValueReferences) return st3(inst_unsupported(INST, "fmi3SetFloat64 with array variables"));
    return st3(inst_set_real(INST, valueReferences, nValueReferences, values));
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Boolean values[], size_t nValues) {
    CHECK_INSTANCE("fmi3GetBoolean");
    (void)nValues;
    for (size_t i = 0; i < nValueReferences; i++) {
        int b;
        if (inst_get_bool(INST, valueReferences + i, 1, &b) != ST_OK) return fmi3Error;
        values[i] = b != 0;
    }
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Boolean values[], size_t nValues) {
    CHECK_INSTANCE("fmi3SetBoolean");
    (void)nValues;
    for (size_t i = 0; i < nValueReferences; i++) {
        int b = values[i] != 0;
        if (inst_set_bool(INST, valueReferences + i, 1, &b) != ST_OK) return fmi3Error;
    }
    return fmi3OK;
}

/* types this FMU has no variables of: fine for an empty request, an error otherwise */
#define NO_VARIABLES(NAME, TYPE, CONST)                                                                \
    fmi3Status NAME(fmi3Instance instance, const fmi3ValueReference valueReferences[],                \
                    size_t nValueReferences, CONST TYPE values[], size_t nValues) {                   \
        (void)valueReferences, (void)values, (void)nValues;                                            \
        CHECK_INSTANCE(#NAME);                                                                         \
        return nValueReferences ? st3(inst_unsupported(INST, #NAME " (no variables of this type)"))    \
                                : fmi3OK;                                                              \
    }

NO_VARIABLES(fmi3GetFloat32, fmi3Float32, )
NO_VARIABLES(fmi3GetInt8, fmi3Int8, )
NO_VARIABLES(fmi3GetUInt8, fmi3UInt8, )
NO_VARIABLES(fmi3GetInt16, fmi3Int16, )
NO_VARIABLES(fmi3GetUInt16, fmi3UInt16, )
NO_VARIABLES(fmi3GetInt32, fmi3Int32, )
NO_VARIABLES(fmi3GetUInt32, fmi3UInt32, )
NO_VARIABLES(fmi3GetInt64, fmi3Int64, )
NO_VARIABLES(fmi3GetUInt64, fmi3UInt64, )
NO_VARIABLES(fmi3GetString, fmi3String, )
NO_VARIABLES(fmi3SetFloat32, fmi3Float32, const)
NO_VARIABLES(fmi3SetInt8, fmi3Int8, const)
NO_VARIABLES(fmi3SetUInt8, fmi3UInt8, const)
NO_VARIABLES(fmi3SetInt16, fmi3Int16, const)
NO_VARIABLES(fmi3SetUInt16, fmi3UInt16, const)
NO_VARIABLES(fmi3SetInt32, fmi3Int32, const)
NO_VARIABLES(fmi3SetUInt32, fmi3UInt32, const)
NO_VARIABLES(fmi3SetInt64, fmi3Int64, const)
NO_VARIABLES(fmi3SetUInt64, fmi3UInt64, const)
NO_VARIABLES(fmi3SetString, fmi3String, const)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues) {
    (void)valueReferences, (void)valueSizes, (void)values, (void)nValues;
    CHECK_INSTANCE("fmi3GetBinary");
    return nValueReferences ? st3(inst_unsupported(INST, "fmi3GetBinary (no Binary variables)")) : fmi3OK;
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues) {
    (void)valueReferences, (void)valueSizes, (void)values, (void)nValues;
    CHECK_INSTANCE("fmi3SetBinary");
    return nValueReferences ? st3(inst_unsupported(INST, "fmi3SetBinary (no Binary variables)")) : fmi3OK;
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Clock values[]) {
    (void)valueReferences, (void)values;
    CHECK_INSTANCE("fmi3GetClock");
    return nValueReferences ? st3(inst_unsupported(INST, "fmi3GetClock (no clocks)")) : fmi3OK;
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Clock values[]) {
    (void)valueReferences, (void)values;
    CHECK_INSTANCE("fmi3SetClock");
    return nValueReferences ? st3(inst_unsupported(INST, "fmi3SetClock (no clocks)")) : fmi3OK;
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    (void)valueReference, (void)nDependencies;
    CHECK_INSTANCE("fmi3GetNumberOfVariableDependencies");
    return st3(inst_unsupported(INST, "fmi3GetNumberOfVariableDependencies"));
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    (void)dependent, (void)elementIndicesOfDependent, (void)independents, (void)elementIndicesOfIndependents;
    (void)dependencyKinds, (void)nDependencies;
    CHECK_INSTANCE("fmi3GetVariableDependencies");
    return st3(inst_unsupported(INST, "fmi3GetVariableDependencies"));
}

/* ------------------------------------------------------------------------- FMU state */

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    CHECK_INSTANCE("fmi3GetFMUState");
    return st3(inst_get_state(INST, (void **)FMUState));
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    if (!instance) return fmi3Error;
    return st3(inst_set_state(INST, FMUState));
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    if (!instance) return fmi3Error;
    return st3(inst_free_state(INST, (void **)FMUState));
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {
    (void)FMUState;
    CHECK_INSTANCE("fmi3SerializedFMUStateSize");
    *size = inst_serialized_size();
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size) {
    CHECK_INSTANCE("fmi3SerializeFMUState");
    if (!FMUState || size < inst_serialized_size())
        return st3(inst_unsupported(INST, "fmi3SerializeFMUState with a NULL state or a too small buffer"));
    memcpy(serializedState, FMUState, inst_serialized_size());
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState) {
    CHECK_INSTANCE("fmi3DeserializeFMUState");
    /* FMUState is an output argument: a fresh state is always allocated */
    return st3(inst_deserialize_state(INST, serializedState, size, (void **)FMUState));
}

/* ------------------------------------------------------------------------- not supported */

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed;
    (void)sensitivity, (void)nSensitivity;
    CHECK_INSTANCE("fmi3GetDirectionalDerivative");
    return st3(inst_unsupported(INST, "fmi3GetDirectionalDerivative"));
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed;
    (void)sensitivity, (void)nSensitivity;
    CHECK_INSTANCE("fmi3GetAdjointDerivative");
    return st3(inst_unsupported(INST, "fmi3GetAdjointDerivative"));
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    CHECK_INSTANCE("fmi3EnterConfigurationMode");
    return st3(inst_unsupported(INST, "fmi3EnterConfigurationMode (no structural parameters)"));
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    CHECK_INSTANCE("fmi3ExitConfigurationMode");
    return st3(inst_unsupported(INST, "fmi3ExitConfigurationMode (no structural parameters)"));
}

/* (the clock arguments are unused by design) */
#ifdef __GNUC__
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
#define NO_CLOCKS(NAME, ...)                                                                           \
    fmi3Status NAME(fmi3Instance instance, const fmi3ValueReference valueReferences[],                \
                    size_t nValueReferences, __VA_ARGS__) {                                            \
        (void)valueReferences, (void)nValueReferences;                                                 \
        CHECK_INSTANCE(#NAME);                                                                         \
        return st3(inst_unsupported(INST, #NAME " (no clocks)"));                                      \
    }

NO_CLOCKS(fmi3GetIntervalDecimal, fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
NO_CLOCKS(fmi3GetIntervalFraction, fmi3UInt64 counters[], fmi3UInt64 resolutions[],
          fmi3IntervalQualifier qualifiers[])
NO_CLOCKS(fmi3GetShiftDecimal, fmi3Float64 shifts[])
NO_CLOCKS(fmi3GetShiftFraction, fmi3UInt64 counters[], fmi3UInt64 resolutions[])
NO_CLOCKS(fmi3SetIntervalDecimal, const fmi3Float64 intervals[])
NO_CLOCKS(fmi3SetIntervalFraction, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
NO_CLOCKS(fmi3SetShiftDecimal, const fmi3Float64 shifts[])
NO_CLOCKS(fmi3SetShiftFraction, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    CHECK_INSTANCE("fmi3EvaluateDiscreteStates");
    return st3(inst_unsupported(INST, "fmi3EvaluateDiscreteStates (no clocks)"));
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    (void)clockReference, (void)activationTime;
    CHECK_INSTANCE("fmi3ActivateModelPartition");
    return st3(inst_unsupported(INST, "fmi3ActivateModelPartition (Scheduled Execution)"));
}

/* ------------------------------------------------------------------------- Model Exchange */

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    CHECK_INSTANCE("fmi3UpdateDiscreteStates");
    int changed = 0;
    Status s = inst_update_discrete(INST, &changed);
    if (discreteStatesNeedUpdate) *discreteStatesNeedUpdate = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (nominalsOfContinuousStatesChanged) *nominalsOfContinuousStatesChanged = fmi3False;
    /* the right-hand side jumps at a mode change: tell event-restarting integrators to restart */
    if (valuesOfContinuousStatesChanged) *valuesOfContinuousStatesChanged = changed ? fmi3True : fmi3False;
    if (nextEventTimeDefined) *nextEventTimeDefined = fmi3False;
    if (nextEventTime) *nextEventTime = 0.0;
    return st3(s);
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    CHECK_INSTANCE("fmi3EnterContinuousTimeMode");
    if (INST->cosim || INST->mode != MODE_EVENT)
        return st3(inst_unsupported(INST, "fmi3EnterContinuousTimeMode outside Event Mode"));
    INST->mode = MODE_CONTINUOUS;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    CHECK_INSTANCE("fmi3CompletedIntegratorStep");
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    CHECK_INSTANCE("fmi3SetTime");
    return st3(inst_set_time(INST, time));
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    CHECK_INSTANCE("fmi3SetContinuousStates");
    return st3(inst_set_states(INST, continuousStates, nContinuousStates));
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    CHECK_INSTANCE("fmi3GetContinuousStateDerivatives");
    return st3(inst_get_derivatives(INST, derivatives, nContinuousStates));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators) {
    CHECK_INSTANCE("fmi3GetEventIndicators");
    return st3(inst_get_indicators(INST, eventIndicators, nEventIndicators));
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates) {
    CHECK_INSTANCE("fmi3GetContinuousStates");
    return st3(inst_get_states(INST, continuousStates, nContinuousStates));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
    CHECK_INSTANCE("fmi3GetNominalsOfContinuousStates");
    return st3(inst_get_nominals(INST, nominals, nContinuousStates));
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
    CHECK_INSTANCE("fmi3GetNumberOfEventIndicators");
    *nEventIndicators = NZ;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
    CHECK_INSTANCE("fmi3GetNumberOfContinuousStates");
    *nContinuousStates = NX;
    return fmi3OK;
}

/* ------------------------------------------------------------------------- Co-Simulation */

fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    CHECK_INSTANCE("fmi3EnterStepMode");
    return st3(inst_enter_step_mode(INST));
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues) {
    (void)valueReferences, (void)nValueReferences, (void)orders, (void)values, (void)nValues;
    CHECK_INSTANCE("fmi3GetOutputDerivatives");
    return st3(inst_unsupported(INST, "fmi3GetOutputDerivatives"));
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePriorToCurrentPoint;
    CHECK_INSTANCE("fmi3DoStep");
    Status s = inst_do_step(INST, currentCommunicationPoint, communicationStepSize);
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (lastSuccessfulTime) *lastSuccessfulTime = INST->s.time;
    return st3(s);
}
