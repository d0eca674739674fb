/* qrh_elem_unset.h - ends an instance of qrh_elem_t.h (GSL's unsource.h): undefines the
 * parameters QE_T, QE_I, QE_U, QE_BITS, QE_REAL and QE_FN the includer defined. No
 * include guard: included once after every instance. */
#undef QE_T
#undef QE_I
#undef QE_U
#undef QE_BITS
#undef QE_REAL
#undef QE_FN
