#pragma once
// The walls a scene's .prm gives (subsection Scene, parameter `Walls`): the sample's box, none,
// or a list of lines and segments at any position and orientation, each fixed, moving at an imposed speed, or
// pushed by an imposed force or pressure, with its own friction. Declared and parsed here
// (ASPECT style); io/ only calls the two functions.
#include <softgrains/core/types.h>
#include <softgrains/scene/scene.h>

#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace softgrains
{
struct WallSpec
{
  Wall wall;  ///< name, unit normal (into the domain), mode, mass, speed, force, friction
  Vec2 point; ///< a point of its line at the start
};

struct SceneWalls
{
  enum class Kind
  {
    box,  ///< the four walls of the sample's box [0, W] x [0, H], driven as the protocol drives them
    none, ///< no walls
    list  ///< the walls of `list`
  };
  Kind                  kind = Kind::box;
  std::vector<WallSpec> list;

  /// Subsection "Scene": `Walls`.
  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Throws InputError("<file>: subsection Scene, parameter 'Walls': <what is wrong>").
  static SceneWalls parse_parameters(dealii::ParameterHandler &prm, const std::string &file);
  /// The list syntax alone (for tests): "name: point x y, normal nx ny[, mode][, mass m][, friction mu]; ...".
  static std::vector<WallSpec> parse_list(const std::string &text);
};
} // namespace softgrains
