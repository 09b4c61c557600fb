// grasp-plugin-check FILE.so: the driver conformance run (see plugin_check.cpp).
int grasp_plugin_check_main(int argc, char** argv);

int main(int argc, char** argv) { return grasp_plugin_check_main(argc, argv); }
