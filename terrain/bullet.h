#pragma once
// The one place Bullet is included (Debian's single-precision build, through pkg-config `bullet`):
// its headers are not warning-clean under -Wall -Wextra, and this project builds with -Werror.

#pragma GCC diagnostic push
#ifdef __clang__  // the fuzz build: clang knows no -Wclass-memaccess
#pragma GCC diagnostic ignored "-Wunknown-warning-option"
#endif
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-variable"
#pragma GCC diagnostic ignored "-Wunused-but-set-variable"
#pragma GCC diagnostic ignored "-Wdeprecated-copy"
#pragma GCC diagnostic ignored "-Wclass-memaccess"
#include <BulletCollision/CollisionDispatch/btInternalEdgeUtility.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletCollision/CollisionShapes/btTriangleInfoMap.h>
#include <btBulletDynamicsCommon.h>
#pragma GCC diagnostic pop

#if defined(BT_USE_DOUBLE_PRECISION)
#error "fieldtrack expects Bullet in single precision (Debian's `bullet` pkg-config module)"
#endif
