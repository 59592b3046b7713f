#include "attacks/attacks.hpp"
#include "pipelines/attack_schema.hpp"
#include "pipelines/commands.hpp"
#include "pipelines/datasets.hpp"
#include "pipelines/pipelines.hpp"

#ifndef UMBI_DEFAULT_DATA_DIR
#define UMBI_DEFAULT_DATA_DIR "data/meshes"
#endif

namespace umbi::app {

engine::Application make_application() {
  engine::Application app;
  app.name = "umbibatch";
  app.description =
      "umbibatch: batch robustness experiments for blind mesh watermarking re-synchronised by umbilical points";
  app.schema.dataset_intake = dataset_intake;
  app.schema.attacks = attack_schemas();
  app.schema.validate_attack = [](const engine::AttackInstance& a) { attacks::validate_attack_options(to_attack_options(a)); };
  for (auto p : {distortion_pipeline(), features_pipeline(), watermark_pipeline(), watermark_cho_pipeline()}) app.pipelines[p.name] = std::move(p);
  app.default_data_roots = {UMBI_DEFAULT_DATA_DIR};
  app.add_commands = add_geometry_commands;
  return app;
}

}  // namespace umbi::app
