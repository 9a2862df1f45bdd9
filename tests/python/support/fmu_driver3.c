/* Drives one FMI 3.0 Co-Simulation FMU through the call sequence of fmu_driver.c (the FMI 2.0
 * driver: the same plan file, the same inputs, the same state round trip, reset and second run)
 * and writes every output it reads, as raw little-endian doubles, so that the x86_64-linux and
 * x86_64-windows builds of an FMI 3.0 FMU, and an FMI 3.0 FMU and its FMI 2.0 twin, can be
 * compared bit for bit (tests/python/distribution/test_windows.py).
 *
 *   fmu_driver3 LIBRARY PLAN RESOURCE_PATH OUTPUT
 *
 * The plan is fmu_driver.c's: its guid line holds the instantiation token (the FMI 2.0 GUID),
 * and an enumeration_input line (vr, value) sets an Enumeration through fmi3SetInt64. FMI 3.0
 * passes the resources as a native path, not a URI. */

#include "fmi3Functions.h"
#include "fmu_plan.h"

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", (int)status, category ? category : "", message ? message : "");
}

static int fail(const char *what) {
    fprintf(stderr, "fmu_driver3: %s\n", what);
    return 1;
}

#define LOAD(type, name)                                                  \
    type name = (type)symbol(library, #name);                             \
    if (!name) return fail("the library does not export " #name)

#define CHECK(call)                                                       \
    do {                                                                  \
        if ((call) != fmi3OK) return fail(#call " did not return fmi3OK"); \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 5) return fail("usage: fmu_driver3 LIBRARY PLAN RESOURCE_PATH OUTPUT");
    const char *problem = read_plan(argv[2]);
    if (problem) return fail(problem);

    Library library = open_library(argv[1]);
    if (!library) return fail("cannot load the library");
    LOAD(fmi3InstantiateCoSimulationTYPE *, fmi3InstantiateCoSimulation);
    LOAD(fmi3EnterInitializationModeTYPE *, fmi3EnterInitializationMode);
    LOAD(fmi3ExitInitializationModeTYPE *, fmi3ExitInitializationMode);
    LOAD(fmi3SetFloat64TYPE *, fmi3SetFloat64);
    LOAD(fmi3SetInt32TYPE *, fmi3SetInt32);
    LOAD(fmi3SetInt64TYPE *, fmi3SetInt64);
    LOAD(fmi3SetBooleanTYPE *, fmi3SetBoolean);
    LOAD(fmi3GetFloat64TYPE *, fmi3GetFloat64);
    LOAD(fmi3DoStepTYPE *, fmi3DoStep);
    LOAD(fmi3GetFMUStateTYPE *, fmi3GetFMUState);
    LOAD(fmi3SetFMUStateTYPE *, fmi3SetFMUState);
    LOAD(fmi3FreeFMUStateTYPE *, fmi3FreeFMUState);
    LOAD(fmi3SerializedFMUStateSizeTYPE *, fmi3SerializedFMUStateSize);
    LOAD(fmi3SerializeFMUStateTYPE *, fmi3SerializeFMUState);
    LOAD(fmi3DeserializeFMUStateTYPE *, fmi3DeserializeFMUState);
    LOAD(fmi3ResetTYPE *, fmi3Reset);
    LOAD(fmi3TerminateTYPE *, fmi3Terminate);
    LOAD(fmi3FreeInstanceTYPE *, fmi3FreeInstance);

    fmi3Instance c = fmi3InstantiateCoSimulation("driven", guid, argv[3], fmi3False, fmi3False, fmi3False, fmi3False,
                                                 NULL, 0, NULL, logger, NULL);
    if (!c) return fail("fmi3InstantiateCoSimulation returned NULL");
    FILE *out = fopen(argv[4], "wb");
    if (!out) return fail("cannot write the output");
    double values[MOST];

    for (int round = 0; round < 2; round++) {
        long last = round == 0 ? steps : 10;
        CHECK(fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0));
        CHECK(fmi3ExitInitializationMode(c));
        fmi3FMUState taken = NULL, restored = NULL;
        long resume = -1;
        for (long step = 0; step < last; step++) {
            double inputs[MOST];
            for (size_t k = 0; k < n_real_inputs; k++) inputs[k] = real_input(k, step);
            fmi3Int32 integers[MOST];
            for (size_t k = 0; k < n_integer_inputs; k++) integers[k] = integer_values[k];
            fmi3Int64 enumerations[MOST];
            for (size_t k = 0; k < n_enumeration_inputs; k++) enumerations[k] = enumeration_values[k];
            fmi3Boolean booleans[MOST];
            for (size_t k = 0; k < n_boolean_inputs; k++) booleans[k] = boolean_input(k, step) ? fmi3True : fmi3False;
            if (n_real_inputs) CHECK(fmi3SetFloat64(c, real_inputs, n_real_inputs, inputs, n_real_inputs));
            if (n_integer_inputs) CHECK(fmi3SetInt32(c, integer_inputs, n_integer_inputs, integers, n_integer_inputs));
            if (n_enumeration_inputs)
                CHECK(fmi3SetInt64(c, enumeration_inputs, n_enumeration_inputs, enumerations, n_enumeration_inputs));
            if (n_boolean_inputs) CHECK(fmi3SetBoolean(c, boolean_inputs, n_boolean_inputs, booleans, n_boolean_inputs));
            fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
            fmi3Float64 reached = -1.0;
            CHECK(fmi3DoStep(c, (double)step * h, h, fmi3True, &event, &terminate, &early, &reached));
            if (event || terminate || early || reached != (double)step * h + h) return fail("fmi3DoStep's flags");
            CHECK(fmi3GetFloat64(c, real_outputs, n_real_outputs, values, n_real_outputs));
            fwrite(values, sizeof(double), n_real_outputs, out);
            if (round == 0 && step == last / 2 && resume < 0) {
                size_t size = 0;
                CHECK(fmi3GetFMUState(c, &taken));
                CHECK(fmi3SerializedFMUStateSize(c, taken, &size));
                fmi3Byte *bytes = malloc(size ? size : 1);
                if (!bytes) return fail("out of memory");
                CHECK(fmi3SerializeFMUState(c, taken, bytes, size));
                CHECK(fmi3DeserializeFMUState(c, bytes, size, &restored));
                free(bytes);
                resume = step;
            }
            if (round == 0 && resume >= 0 && step == resume + 3 && restored) {
                CHECK(fmi3SetFMUState(c, restored));
                CHECK(fmi3FreeFMUState(c, &restored));
                CHECK(fmi3FreeFMUState(c, &taken));
                restored = NULL;
                step = resume; /* the loop goes on from the step after the one the state was taken at */
            }
        }
        if (round == 0) CHECK(fmi3Reset(c));
    }
    CHECK(fmi3Terminate(c));
    fmi3FreeInstance(c);
    if (fclose(out) != 0) return fail("cannot finish the output");
    return 0;
}
