// A Pose as an OSG matrix (row-vector convention: p_world = p_local * M).
#pragma once

#include <osg/Matrixd>

#include "geometry/pose.hpp"

namespace sonarsim {

inline osg::Matrixd toOsgMatrix(const Pose& p) {
    const auto& q = p.Rot();
    return osg::Matrixd::rotate(osg::Quat(q.X(), q.Y(), q.Z(), q.W())) *
           osg::Matrixd::translate(p.Pos().X(), p.Pos().Y(), p.Pos().Z());
}

}  // namespace sonarsim
