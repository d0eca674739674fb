/* abaqus.h - what the Abaqus-style interface adapters share (internal): the PROPS codec
 * is public (qrhyper.h: qrh_umat_props_*); the report-once table and the Fortran name
 * helpers are here. The UMAT (umat.c) is one adapter; a second FE interface joins as one
 * more file using the same pieces. */
#ifndef QRH_ABAQUS_H
#define QRH_ABAQUS_H

#include <stddef.h>

#include "qrh_internal.h"

/* Length of a Fortran CHARACTER*80 name without trailing blanks/NULs (at most 80). */
size_t qrhi_fortran_name_length(const char *name, size_t len);
/* Whether to report a failure of the material called name[0..n): QRHI_REPORT_FIRST the
 * first time for this name, QRHI_REPORT_FULL once when the table of reported names is full
 * (QRHI_REPORT_SLOTS distinct materials; nothing is reported after that), else
 * QRHI_REPORT_NONE. Thread-safe (C11 atomics). */
enum { QRHI_REPORT_NONE = 0, QRHI_REPORT_FIRST = 1, QRHI_REPORT_FULL = 2 };
#define QRHI_REPORT_SLOTS 64
int qrhi_report_first(const char *name, size_t n);
/* 1 when a (Fortran) material name starts with CalculiX's total-Lagrangian prefix
 * "@ABAQUS_" (case-insensitive). */
int qrhi_is_calculix_tl_name(const char *name, size_t n);

#endif
