/* Drives one FMI 2.0 Co-Simulation FMU through the whole call sequence and writes every output
 * it reads, as raw little-endian doubles, so that two builds of the same FMU (the linux64 .so
 * compiled with gcc, the win64 .dll compiled with MinGW and run under wine) can be compared
 * bit for bit. The same source is compiled for both platforms (tests/python/distribution/test_windows.py).
 *
 *   fmu_driver LIBRARY PLAN RESOURCE_URI OUTPUT
 *
 * PLAN is a text file written by the test from the FMU's modelDescription.xml, in the form
 * fmu_plan.h reads (an FMI 2.0 plan has no enumeration_input lines).
 *
 * The sequence: instantiate with the resource location, setupExperiment, enter and exit
 * initialisation, then per step set the inputs, doStep and get the outputs. Halfway, the state
 * is taken, serialised, deserialised into a second state and set back after three more steps,
 * and the run goes on from there (so the outputs after it repeat those three steps). At the end
 * the instance is reset, initialised again and run for ten more steps, then terminated and
 * freed. Exit status 0 only when every call returned fmi2OK. */

#include "fmi2Functions.h"
#include "fmu_plan.h"

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    fprintf(stderr, "[%s %d %s] %s\n", instance ? instance : "", (int)status, category ? category : "",
            message ? message : "");
}

static int fail(const char *what) {
    fprintf(stderr, "fmu_driver: %s\n", what);
    return 1;
}

#define LOAD(type, name)                                                  \
    type name = (type)symbol(library, #name);                             \
    if (!name) return fail("the library does not export " #name)

#define CHECK(call)                                                       \
    do {                                                                  \
        if ((call) != fmi2OK) return fail(#call " did not return fmi2OK"); \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 5) return fail("usage: fmu_driver LIBRARY PLAN RESOURCE_URI OUTPUT");
    const char *problem = read_plan(argv[2]);
    if (problem) return fail(problem);
    if (n_enumeration_inputs) return fail("an FMI 2.0 FMU has no enumeration inputs (they are Integers)");

    Library library = open_library(argv[1]);
    if (!library) return fail("cannot load the library");
    LOAD(fmi2InstantiateTYPE *, fmi2Instantiate);
    LOAD(fmi2SetupExperimentTYPE *, fmi2SetupExperiment);
    LOAD(fmi2EnterInitializationModeTYPE *, fmi2EnterInitializationMode);
    LOAD(fmi2ExitInitializationModeTYPE *, fmi2ExitInitializationMode);
    LOAD(fmi2SetRealTYPE *, fmi2SetReal);
    LOAD(fmi2SetIntegerTYPE *, fmi2SetInteger);
    LOAD(fmi2SetBooleanTYPE *, fmi2SetBoolean);
    LOAD(fmi2GetRealTYPE *, fmi2GetReal);
    LOAD(fmi2DoStepTYPE *, fmi2DoStep);
    LOAD(fmi2GetFMUstateTYPE *, fmi2GetFMUstate);
    LOAD(fmi2SetFMUstateTYPE *, fmi2SetFMUstate);
    LOAD(fmi2FreeFMUstateTYPE *, fmi2FreeFMUstate);
    LOAD(fmi2SerializedFMUstateSizeTYPE *, fmi2SerializedFMUstateSize);
    LOAD(fmi2SerializeFMUstateTYPE *, fmi2SerializeFMUstate);
    LOAD(fmi2DeSerializeFMUstateTYPE *, fmi2DeSerializeFMUstate);
    LOAD(fmi2ResetTYPE *, fmi2Reset);
    LOAD(fmi2TerminateTYPE *, fmi2Terminate);
    LOAD(fmi2FreeInstanceTYPE *, fmi2FreeInstance);

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("driven", fmi2CoSimulation, guid, argv[3], &callbacks, fmi2False, fmi2False);
    if (!c) return fail("fmi2Instantiate returned NULL");
    FILE *out = fopen(argv[4], "wb");
    if (!out) return fail("cannot write the output");
    double values[MOST];

    for (int round = 0; round < 2; round++) {
        long last = round == 0 ? steps : 10;
        CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
        CHECK(fmi2EnterInitializationMode(c));
        CHECK(fmi2ExitInitializationMode(c));
        fmi2FMUstate taken = NULL, restored = NULL;
        long resume = -1;
        for (long step = 0; step < last; step++) {
            double inputs[MOST];
            for (size_t k = 0; k < n_real_inputs; k++) inputs[k] = real_input(k, step);
            fmi2Integer integers[MOST];
            for (size_t k = 0; k < n_integer_inputs; k++) integers[k] = integer_values[k];
            fmi2Boolean booleans[MOST];
            for (size_t k = 0; k < n_boolean_inputs; k++) booleans[k] = boolean_input(k, step) ? fmi2True : fmi2False;
            if (n_real_inputs) CHECK(fmi2SetReal(c, real_inputs, n_real_inputs, inputs));
            if (n_integer_inputs) CHECK(fmi2SetInteger(c, integer_inputs, n_integer_inputs, integers));
            if (n_boolean_inputs) CHECK(fmi2SetBoolean(c, boolean_inputs, n_boolean_inputs, booleans));
            CHECK(fmi2DoStep(c, (double)step * h, h, fmi2True));
            CHECK(fmi2GetReal(c, real_outputs, n_real_outputs, values));
            fwrite(values, sizeof(double), n_real_outputs, out);
            if (round == 0 && step == last / 2 && resume < 0) {
                size_t size = 0;
                CHECK(fmi2GetFMUstate(c, &taken));
                CHECK(fmi2SerializedFMUstateSize(c, taken, &size));
                fmi2Byte *bytes = malloc(size ? size : 1);
                if (!bytes) return fail("out of memory");
                CHECK(fmi2SerializeFMUstate(c, taken, bytes, size));
                CHECK(fmi2DeSerializeFMUstate(c, bytes, size, &restored));
                free(bytes);
                resume = step;
            }
            if (round == 0 && resume >= 0 && step == resume + 3 && restored) {
                CHECK(fmi2SetFMUstate(c, restored));
                CHECK(fmi2FreeFMUstate(c, &restored));
                CHECK(fmi2FreeFMUstate(c, &taken));
                restored = NULL;
                step = resume; /* the loop goes on from the step after the one the state was taken at */
            }
        }
        if (round == 0) CHECK(fmi2Reset(c));
    }
    CHECK(fmi2Terminate(c));
    fmi2FreeInstance(c);
    if (fclose(out) != 0) return fail("cannot finish the output");
    return 0;
}
