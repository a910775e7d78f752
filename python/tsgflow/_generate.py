"""tsgflow.generate(kind, **options): the generators of `tsgflow generate`."""

import numpy as np

from . import _tsgflow

# (kind, option names, flag names) with the CLI's spelling ("bar-mass"; pass bar_mass=)
_TABLE = {k: (tuple(o), tuple(f)) for k, o, f in _tsgflow.generators()}
GENERATORS = tuple(_TABLE)


def _text(key, value):
    """An option value as the CLI's text: True/False for flags, "x,y,z" for vectors."""
    if isinstance(value, (bool, np.bool_)):
        return "on" if value else "off"
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple, np.ndarray)):
        return ",".join(repr(float(v)) for v in np.asarray(value, dtype=float).ravel())
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    raise TypeError("tsgflow.generate: option %s: unsupported value %r" % (key, value))


def generate(kind, **options):
    """A generated model: ``generate("prism", fluid="water")``; options as the CLI's
    ``tsgflow generate KIND --help`` with '-' written '_' (``bar_mass=0.3``), flags as
    booleans (``ground=True``), vectors as sequences (``flow_velocity=[1, 0, 0]``),
    ``name="..."`` as --name. Unknown options and bad values raise ValueError; a
    combination the generator refuses raises ModelError (docs/generators.md)."""
    from . import Model
    if kind not in _TABLE:
        raise ValueError("tsgflow.generate: unknown kind %r (%s)" % (kind, ", ".join(GENERATORS)))
    text_opts = {k: _text(k, v) for k, v in options.items()}
    c, text = _tsgflow.generate(kind, text_opts)
    return Model(_c=c, _text=text, _name="<generate %s>" % kind)


def options(kind):
    """The option names of a kind, in the CLI's spelling (flags included)."""
    o, f = _TABLE[kind]
    return o + f
