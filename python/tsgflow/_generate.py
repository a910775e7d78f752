"""tsgflow.generate(kind, **options): the generators of `tsgflow generate`."""

from . import _tsgflow

GENERATORS = tuple(_tsgflow.generators()) if hasattr(_tsgflow, "generators") else ()


def generate(kind, **options):
    """A generated model: ``generate("prism", fluid="water")``; options as the CLI's
    ``tsgflow generate KIND`` options with '-' written '_' (docs/generators.md)."""
    if not hasattr(_tsgflow, "generate"):
        raise NotImplementedError(
            "tsgflow.generate: the public generators (include/tsgflow_generators.h) are not "
            "wrapped in this version; write the model with `tsgflow generate KIND -o FILE` and "
            "tsgflow.load(FILE)")
    from . import Model
    c, text = _tsgflow.generate(kind, options)
    return Model(_c=c, _text=text, _name="<generate %s>" % kind)
