/* qrh_lane_end.h - close the region opened by qrh_lane_begin.h (re-includable). */
#if defined(__x86_64__) || defined(__i386__)
#if QRH_LANE_ISA == 2 || QRH_LANE_ISA == 1
#if defined(__clang__)
#pragma clang attribute pop
#elif defined(__GNUC__)
#pragma GCC pop_options
#endif
#endif
#endif
