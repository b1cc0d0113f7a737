#pragma once
// GLSL for the analytic stripe match of §5.2 unrolled for one spacing d and radius r.
//
// On each half-pixel subrange m the match needs A = sum sigma_i (w_i - a_i) and
// C = sum (w_i - a_i)^2, where the branch (sigma_i, a_i) of every tap depends on d, r and m
// only (core::stripeBranch). This writes them in as constants, so each subrange costs two
// dot products with w (C without sum w_i^2, which every subrange shares and the minimum
// does not need). On llvmpipe the loop form that worked them out per pixel (gone from the
// shaders since) was about a third of the stripe passes.
#include <string>

namespace hedcut {

// The function `float bestShiftUnrolled(float w[2r+1])`, returning the best x as
// matchStripe finds it: inserted ahead of the stripe shaders, whose matchPhase calls it.
std::string unrolledMatchSource(int spacing, int radius);

}  // namespace hedcut
