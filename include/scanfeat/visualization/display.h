// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file display.h
/// An X display for VTK's off-screen rendering (Debian's VTK renders through GLX).
#include <string>

#include "scanfeat/status.h"

namespace scanfeat {

/// Make sure DISPLAY names a reachable X server: keep a working DISPLAY (a desktop, or
/// xvfb-run), otherwise start a private Xvfb for the life of the process. Fails with a message
/// saying what to install when neither is possible. Safe to call repeatedly.
Status ensureDisplay();

}  // namespace scanfeat
