#pragma once

namespace rocket6::output {

/// Writes v as printf's "%.12g" does (and std::to_chars(..., chars_format::general, 12)): the
/// exact binary value rounded to 12 significant digits, trailing zeros dropped, scientific
/// notation below 1e-4 and from 1e12. Returns the end of what it wrote: at most 19 characters
/// ("-1.23456789012e-308"), no terminating NUL.
///
/// Byte for byte what std::to_chars writes (test NumberText.*), in about a third of its time
/// for the numbers a trajectory holds: those from 1e-16 to 1e38 are scaled by an exact power of
/// ten in 64-bit extended precision, whose one rounding (at most 2^-24 of the 12-digit integer)
/// cannot change the digit rounding unless the scaled value lies within 2^-23 of a rounding
/// tie; there, and for every other number, std::to_chars writes it. Where long double is not
/// the x87 format, or its arithmetic is not carried out in it (under valgrind), std::to_chars
/// writes every number.
char* WriteG12(char* out, double v);

}  // namespace rocket6::output
