/* FMI 2.0 layer (Model Exchange and Co-Simulation) over fmi_common.c.
 *
 * The whole FMU is this one translation unit: the generic parts are included below with internal
 * linkage, so only the fmi2* functions are external symbols (internal.h). */
#include "stiffness_table.c"
#include "model.c"
#include "fmi_common.c"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmi_common.h"

#define INST ((Instance *)c)
#define CHECK_INSTANCE(fn)                                                                             \
    if (!c) return fmi2Error;                                                                          \
    if (INST->mode == MODE_ERROR && strcmp(fn, "fmi2Reset") != 0) {                                    \
        inst_log(INST, ST_ERROR, "logStatusError", "%s: the instance is in the error state", fn);      \
        return fmi2Error;                                                                              \
    }

/* the FMI 2.0 logger takes a printf format: pass the message with '%' doubled (no varargs, which
 * importers written in other languages cannot read) */
static void logger2(Instance *c, Status st, const char *category, const char *message) {
    const fmi2CallbackFunctions *cb = c->callbacks;
    if (!cb || !cb->logger) return;
    char buf[2048];
    size_t j = 0;
    for (const char *p = message; *p && j + 2 < sizeof buf; p++) {
        if (*p == '%') buf[j++] = '%';
        buf[j++] = *p;
    }
    buf[j] = '\0';
    cb->logger(cb->componentEnvironment, c->name, (fmi2Status)st, category, buf);
}

static fmi2Status st2(Status s) { return (fmi2Status)s; }

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    (void)nCategories;
    (void)categories;
    if (!c) return fmi2Error;
    INST->logging_on = loggingOn;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible;
    if (!functions || !functions->logger) return NULL;
    Instance tmp = {0};
    tmp.name = (char *)(instanceName ? instanceName : "itvms");
    tmp.callbacks = functions;
    tmp.log = logger2;
    if (!fmuGUID || strcmp(fmuGUID, MODEL_GUID) != 0) {
        inst_log(&tmp, ST_ERROR, "logStatusError", "fmi2Instantiate: GUID %s does not match %s",
                 fmuGUID ? fmuGUID : "(null)", MODEL_GUID);
        return NULL;
    }
    char *dir = NULL;
    if (fmuResourceLocation && *fmuResourceLocation) {
        size_t n = strlen(fmuResourceLocation) + 2;
        dir = malloc(n);
        if (!dir) return NULL;
        if (uri_to_path(fmuResourceLocation, dir, n) != 0) {
            inst_log(&tmp, ST_WARNING, "logStatusWarning", "fmi2Instantiate: resource location %s is not a "
                     "local file URI: using the embedded stiffness table", fmuResourceLocation);
            free(dir);
            dir = NULL;
        }
    }
    Instance *inst = inst_new(instanceName, dir, fmuType == fmi2CoSimulation, logger2,
                              functions->componentEnvironment, functions, sizeof *functions, loggingOn);
    free(dir);
    if (!inst) inst_log(&tmp, ST_ERROR, "logStatusError", "%s", "fmi2Instantiate: out of memory");
    return inst;
}

void fmi2FreeInstance(fmi2Component c) { inst_free(INST); }


fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    CHECK_INSTANCE("fmi2SetupExperiment");
    if (INST->mode != MODE_INSTANTIATED)
        return st2(inst_unsupported(INST, "fmi2SetupExperiment after fmi2EnterInitializationMode"));
    if (!isfinite(startTime)) return st2(inst_unsupported(INST, "fmi2SetupExperiment with a non-finite start time"));
    INST->s.time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    CHECK_INSTANCE("fmi2EnterInitializationMode");
    return st2(inst_enter_init(INST));
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    CHECK_INSTANCE("fmi2ExitInitializationMode");
    return st2(inst_exit_init(INST));
}

fmi2Status fmi2Terminate(fmi2Component c) {
    if (!c) return fmi2Error;
    INST->mode = MODE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    if (!c) return fmi2Error;
    inst_reset(INST);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    CHECK_INSTANCE("fmi2GetReal");
    return st2(inst_get_real(INST, vr, nvr, value));
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    (void)vr;
    (void)value;
    CHECK_INSTANCE("fmi2GetInteger");
    return nvr ? st2(inst_unsupported(INST, "fmi2GetInteger (the FMU has no Integer variables)")) : fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    CHECK_INSTANCE("fmi2GetBoolean");
    int tmp[16];
    for (size_t i = 0; i < nvr; i += 16) {
        size_t m = nvr - i < 16 ? nvr - i : 16;
        if (inst_get_bool(INST, vr + i, m, tmp) != ST_OK) return fmi2Error;
        for (size_t j = 0; j < m; j++) value[i + j] = tmp[j];
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    (void)vr;
    (void)value;
    CHECK_INSTANCE("fmi2GetString");
    return nvr ? st2(inst_unsupported(INST, "fmi2GetString (the FMU has no String variables)")) : fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    CHECK_INSTANCE("fmi2SetReal");
    return st2(inst_set_real(INST, vr, nvr, value));
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    (void)vr;
    (void)value;
    CHECK_INSTANCE("fmi2SetInteger");
    return nvr ? st2(inst_unsupported(INST, "fmi2SetInteger (the FMU has no Integer variables)")) : fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    CHECK_INSTANCE("fmi2SetBoolean");
    int tmp[16];
    for (size_t i = 0; i < nvr; i += 16) {
        size_t m = nvr - i < 16 ? nvr - i : 16;
        for (size_t j = 0; j < m; j++) tmp[j] = value[i + j];
        if (inst_set_bool(INST, vr + i, m, tmp) != ST_OK) return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    (void)vr;
    (void)value;
    CHECK_INSTANCE("fmi2SetString");
    return nvr ? st2(inst_unsupported(INST, "fmi2SetString (the FMU has no String variables)")) : fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    CHECK_INSTANCE("fmi2GetFMUstate");
    return st2(inst_get_state(INST, (void **)FMUstate));
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    CHECK_INSTANCE("fmi2SetFMUstate");
    return st2(inst_set_state(INST, FMUstate));
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    if (!c) return fmi2Error;
    return st2(inst_free_state(INST, (void **)FMUstate));
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    (void)FMUstate;
    CHECK_INSTANCE("fmi2SerializedFMUstateSize");
    *size = inst_serialized_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    CHECK_INSTANCE("fmi2SerializeFMUstate");
    if (!FMUstate || size < inst_serialized_size())
        return st2(inst_unsupported(INST, "fmi2SerializeFMUstate with a NULL state or a too small buffer"));
    memcpy(serializedState, FMUstate, inst_serialized_size());
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    CHECK_INSTANCE("fmi2DeSerializeFMUstate");
    /* FMUstate is an output argument: a fresh state is always allocated (never written through
     * the caller's possibly uninitialised pointer) */
    return st2(inst_deserialize_state(INST, serializedState, size, (void **)FMUstate));
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    CHECK_INSTANCE("fmi2GetDirectionalDerivative");
    return st2(inst_unsupported(INST, "fmi2GetDirectionalDerivative"));
}

/* ------------------------------------------------------------------------- Model Exchange */

fmi2Status fmi2EnterEventMode(fmi2Component c) {
    CHECK_INSTANCE("fmi2EnterEventMode");
    if (INST->cosim || (INST->mode != MODE_CONTINUOUS && INST->mode != MODE_EVENT))
        return st2(inst_unsupported(INST, "fmi2EnterEventMode outside Continuous-Time Mode"));
    INST->mode = MODE_EVENT;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *eventInfo) {
    CHECK_INSTANCE("fmi2NewDiscreteStates");
    int changed = 0;
    Status s = inst_update_discrete(INST, &changed);
    eventInfo->newDiscreteStatesNeeded = fmi2False;
    eventInfo->terminateSimulation = fmi2False;
    eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
    /* the right-hand side jumps at a mode change: tell event-restarting integrators to restart */
    eventInfo->valuesOfContinuousStatesChanged = changed ? fmi2True : fmi2False;
    eventInfo->nextEventTimeDefined = fmi2False;
    eventInfo->nextEventTime = 0.0;
    return st2(s);
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    CHECK_INSTANCE("fmi2EnterContinuousTimeMode");
    if (INST->cosim || INST->mode != MODE_EVENT)
        return st2(inst_unsupported(INST, "fmi2EnterContinuousTimeMode outside Event Mode"));
    INST->mode = MODE_CONTINUOUS;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    CHECK_INSTANCE("fmi2CompletedIntegratorStep");
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    CHECK_INSTANCE("fmi2SetTime");
    return st2(inst_set_time(INST, time));
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    CHECK_INSTANCE("fmi2SetContinuousStates");
    return st2(inst_set_states(INST, x, nx));
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    CHECK_INSTANCE("fmi2GetDerivatives");
    return st2(inst_get_derivatives(INST, derivatives, nx));
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    CHECK_INSTANCE("fmi2GetEventIndicators");
    return st2(inst_get_indicators(INST, eventIndicators, ni));
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    CHECK_INSTANCE("fmi2GetContinuousStates");
    return st2(inst_get_states(INST, x, nx));
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    CHECK_INSTANCE("fmi2GetNominalsOfContinuousStates");
    return st2(inst_get_nominals(INST, x_nominal, nx));
}

/* ------------------------------------------------------------------------- Co-Simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    CHECK_INSTANCE("fmi2SetRealInputDerivatives");
    return st2(inst_unsupported(INST, "fmi2SetRealInputDerivatives"));
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    CHECK_INSTANCE("fmi2GetRealOutputDerivatives");
    return st2(inst_unsupported(INST, "fmi2GetRealOutputDerivatives"));
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    CHECK_INSTANCE("fmi2DoStep");
    return st2(inst_do_step(INST, currentCommunicationPoint, communicationStepSize));
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    CHECK_INSTANCE("fmi2CancelStep");
    return st2(inst_unsupported(INST, "fmi2CancelStep (fmi2DoStep never returns fmi2Pending)"));
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)s, (void)value;
    CHECK_INSTANCE("fmi2GetStatus");
    return st2(inst_unsupported(INST, "fmi2GetStatus"));
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    CHECK_INSTANCE("fmi2GetRealStatus");
    if (s == fmi2LastSuccessfulTime) {
        *value = INST->s.time;
        return fmi2OK;
    }
    return st2(inst_unsupported(INST, "fmi2GetRealStatus for this status kind"));
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s, (void)value;
    CHECK_INSTANCE("fmi2GetIntegerStatus");
    return st2(inst_unsupported(INST, "fmi2GetIntegerStatus"));
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    CHECK_INSTANCE("fmi2GetBooleanStatus");
    if (s == fmi2Terminated) {
        *value = fmi2False;
        return fmi2OK;
    }
    return st2(inst_unsupported(INST, "fmi2GetBooleanStatus for this status kind"));
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)s, (void)value;
    CHECK_INSTANCE("fmi2GetStringStatus");
    return st2(inst_unsupported(INST, "fmi2GetStringStatus"));
}
