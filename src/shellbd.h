/* shellbd.h: the whole public API. */
#ifndef SHELLBD_H
#define SHELLBD_H
#include "shellbd/status.h"
#include "shellbd/meta.h"
#include "shellbd/parse.h"
#include "shellbd/output.h"
#include "shellbd/rng.h"
#include "shellbd/network.h"
#include "shellbd/neighbours.h"
#include "shellbd/forces.h"
#include "shellbd/preset.h"
#include "shellbd/build.h"
#include "shellbd/bd.h"
#include "shellbd/observe.h"
#include "shellbd/stats.h"
#include "shellbd/table.h"
#include "shellbd/hessian.h"
#include "shellbd/zerot.h"
#include "shellbd/protocol.h"
#include "shellbd/sweep.h"
#include "shellbd/version.h"
#endif
