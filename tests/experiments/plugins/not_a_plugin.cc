// A shared library that is no fieldtrack plug-in: it defines none of the entry points.
extern "C" int not_a_fieldtrack_plugin() { return 42; }
