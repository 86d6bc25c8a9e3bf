// OSG geometry for the SDF primitive shapes, in the SDF shape's own frame.
#pragma once

#include <osg/Node>

#include "geometry/pose.hpp"

namespace sonarsim::scene {

osg::ref_ptr<osg::Node> makeBox(const Vec3& size);
osg::ref_ptr<osg::Node> makeCylinder(double radius, double length);  // axis along z
osg::ref_ptr<osg::Node> makeSphere(double radius);
// A finite rectangle through the origin with the given normal; its first
// side runs along the normal's projection of the x axis, as in Gazebo.
osg::ref_ptr<osg::Node> makePlane(const Vec3& normal, double sizeX, double sizeY);

}  // namespace sonarsim::scene
