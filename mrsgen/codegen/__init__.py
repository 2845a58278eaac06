"""Stage 3: the C package of a spec (rendered templates, emitted CasADi functions, the copied
runtime), written atomically and compiled by the system C compiler."""

from .compiler import CompileError, build_shared, cache_root, compile_object
from .package import write_package
from .render import generate

__all__ = ["CompileError", "build_shared", "cache_root", "compile_object", "generate",
           "write_package"]
