// The program of each segflow_link_check_<layer> target: it links one layer whole (every object
// file) against only the layers below it (cmake/layers.cmake), so a call that points up a layer
// is an undefined reference and fails the build. It does nothing when run.
int main() { return 0; }
