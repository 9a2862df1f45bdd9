/* What the two drivers share (fmu_driver.c for FMI 2.0, fmu_driver3.c for FMI 3.0): loading a
 * shared library on either platform, the plan file, and the inputs of each step. The plan:
 *   guid <guid or instantiation token>
 *   steps <n> <step size>
 *   real_input <vr> <amplitude>      (any number of each)
 *   integer_input <vr> <value>
 *   enumeration_input <vr> <value>   (FMI 3.0: set through fmi3SetInt64)
 *   boolean_input <vr>
 *   real_output <vr>
 * The inputs change every step by exact arithmetic (no libm: the two platforms' libraries may
 * round sin() differently, the FMUs must not be blamed for that). */
#ifndef FMU_PLAN_H
#define FMU_PLAN_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE Library;
static Library open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(Library library, const char *name) { return (void *)GetProcAddress(library, name); }
#else
#include <dlfcn.h>
typedef void *Library;
static Library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(Library library, const char *name) { return dlsym(library, name); }
#endif

#define MOST 512

/* Value references are unsigned int in FMI 2.0 and uint32_t in FMI 3.0: the same type here. */
static unsigned int real_inputs[MOST], integer_inputs[MOST], enumeration_inputs[MOST], boolean_inputs[MOST],
    real_outputs[MOST];
static double amplitudes[MOST];
static int integer_values[MOST];
static long long enumeration_values[MOST];
static size_t n_real_inputs, n_integer_inputs, n_enumeration_inputs, n_boolean_inputs, n_real_outputs;
static char guid[256];
static long steps;
static double h;

/* Reads the plan; NULL when it is good, else what is wrong with it. */
static const char *read_plan(const char *path) {
    FILE *plan = fopen(path, "r");
    if (!plan) return "cannot open the plan";
    char word[64];
    const char *problem = NULL;
    while (!problem && fscanf(plan, "%63s", word) == 1) {
        if (!strcmp(word, "guid")) {
            if (fscanf(plan, "%255s", guid) != 1) problem = "bad guid line";
        } else if (!strcmp(word, "steps")) {
            if (fscanf(plan, "%ld %lf", &steps, &h) != 2) problem = "bad steps line";
        } else if (!strcmp(word, "real_input") && n_real_inputs < MOST) {
            if (fscanf(plan, "%u %lf", &real_inputs[n_real_inputs], &amplitudes[n_real_inputs]) != 2) problem = "bad real_input";
            n_real_inputs++;
        } else if (!strcmp(word, "integer_input") && n_integer_inputs < MOST) {
            if (fscanf(plan, "%u %d", &integer_inputs[n_integer_inputs], &integer_values[n_integer_inputs]) != 2)
                problem = "bad integer_input";
            n_integer_inputs++;
        } else if (!strcmp(word, "enumeration_input") && n_enumeration_inputs < MOST) {
            if (fscanf(plan, "%u %lld", &enumeration_inputs[n_enumeration_inputs], &enumeration_values[n_enumeration_inputs]) != 2)
                problem = "bad enumeration_input";
            n_enumeration_inputs++;
        } else if (!strcmp(word, "boolean_input") && n_boolean_inputs < MOST) {
            if (fscanf(plan, "%u", &boolean_inputs[n_boolean_inputs]) != 1) problem = "bad boolean_input";
            n_boolean_inputs++;
        } else if (!strcmp(word, "real_output") && n_real_outputs < MOST) {
            if (fscanf(plan, "%u", &real_outputs[n_real_outputs]) != 1) problem = "bad real_output";
            n_real_outputs++;
        } else {
            problem = "an unknown or excess plan line";
        }
    }
    fclose(plan);
    if (!problem && (steps < 8 || h <= 0.0)) problem = "the plan needs at least 8 steps of a positive size";
    return problem;
}

/* The value of input k at step `step`: a staircase of exact binary fractions. */
static double real_input(size_t k, long step) { return amplitudes[k] * (double)((step * 7 + (long)k * 3) % 17 - 8) / 8.0; }

/* Boolean input k at step `step`: alternating every five steps. */
static int boolean_input(size_t k, long step) { return (step / 5 + (long)k) % 2 != 0; }

#endif
