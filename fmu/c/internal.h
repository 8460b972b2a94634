/* Linkage of the FMU's internal functions and data.
 *
 * The FMU is compiled as ONE translation unit (fmi2.c / fmi3.c include the other .c files), and
 * everything except the FMI functions is static: a source FMU linked statically next to another
 * one exports no symbol besides the (optionally FMI2_FUNCTION_PREFIX / FMI3_FUNCTION_PREFIX
 * prefixed) FMI API. Tests compile with -DITVMS_INTERNAL= to reach the internals. */
#ifndef ITVMS_INTERNAL_H
#define ITVMS_INTERNAL_H

#ifndef ITVMS_INTERNAL
#ifdef __GNUC__
#define ITVMS_INTERNAL static __attribute__((unused))
#else
#define ITVMS_INTERNAL static
#endif
#endif

#endif
