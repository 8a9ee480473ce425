"""`python3 -m fieldtrack [--import MODULE]... COMMAND ...`: the fieldtrack command line, run
in-process after importing the user's modules (a module name or a .py file), so that the Python
components they register can be selected; `batch` runs its children the same way."""

import importlib
import importlib.util
import os
import sys

import fieldtrack
from fieldtrack import _core


def _import(spec):
    """Imports a module by name, or a .py file under its own name (not as __main__, so its
    `if __name__ == "__main__":` block does not run)."""
    if spec.endswith(".py") or os.sep in spec:
        path = os.path.abspath(spec)
        name = "fieldtrack_user_" + os.path.splitext(os.path.basename(path))[0]
        loader_spec = importlib.util.spec_from_file_location(name, path)
        if loader_spec is None or not os.path.isfile(path):
            raise ImportError("--import %s: no such Python file" % spec)
        module = importlib.util.module_from_spec(loader_spec)
        module._fieldtrack_import_path = path  # so a batch's children import the same file
        sys.modules[name] = module
        loader_spec.loader.exec_module(module)
        return path
    importlib.import_module(spec)
    return spec


def main(argv=None):
    args = list(sys.argv[1:] if argv is None else argv)
    imports = []
    while args and (args[0] == "--import" or args[0].startswith("--import=")):
        if args[0] == "--import":
            if len(args) < 2:
                print("fieldtrack: error: --import needs a module name or a .py file", file=sys.stderr)
                return 2
            spec, args = args[1], args[2:]
        else:
            spec, args = args[0].split("=", 1)[1], args[1:]
        try:
            imports.append(_import(spec))
        except Exception as e:  # the user's module: any error is theirs, reported in one line
            print("fieldtrack: error: --import %s: %s: %s" % (spec, type(e).__name__, e), file=sys.stderr)
            return 2
    modules = list(dict.fromkeys(imports + fieldtrack._component_modules))
    _core.set_batch_child_program(fieldtrack._child_program(modules))
    sys.stdout.flush()
    return _core.cli_main(["fieldtrack"] + args)


if __name__ == "__main__":
    sys.exit(main())
