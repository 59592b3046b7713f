#include "pipelines/pipelines.hpp"

int main(int argc, char** argv) {
  auto app = umbi::app::make_application();
  return engine::run_cli(app, argc, argv);
}
