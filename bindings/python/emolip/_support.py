"""What the rest of the package shares: the library handle, errors, names and
where the shipped data lives."""

import ctypes
import enum
import os
import threading

from . import _ffi

__all__ = ["EmolipError", "FallbackWarning", "Status", "LIPS", "EMOTIONS", "DATA_ENV"]

DATA_ENV = "EMOLIP_DATA_DIR"
ERRCAP = 1024


def lib():
    """The loaded library (see _ffi.load for where it is looked for)."""
    return _ffi.load()


def _names(c_enum, prefix):
    """Enum members with the C prefix taken off, without the sentinels (those
    ending in '_' and the counts named EMOLIP_N...)."""
    out = {}
    for member in c_enum:
        name = member.name
        if name.endswith("_") or not name.startswith(prefix):
            continue
        out[name[len(prefix):]] = member.value
    return out


#: Status codes of the library, with their pinned values (``Status.ERR_PARSE``).
Status = enum.IntEnum("Status", _names(_ffi.emolip_status, "EMOLIP_"), module=__name__)
Status.__doc__ = "Status codes of the library: OK, AGAIN, DONE and the negative ERR_* errors."

#: The seven labial parameters, in the order of every array of seven.
LIPS = tuple(name for name, _ in sorted(_names(_ffi.emolip_lip, "EMOLIP_LIP_").items(),
                                        key=lambda kv: kv[1]))
#: The recorded emotions, in the row order of every emotion matrix.
EMOTIONS = tuple(name.lower() for name, _ in
                 sorted(_names(_ffi.emolip_emotion_id, "EMOLIP_EMOTION_").items(),
                        key=lambda kv: kv[1]))
KINDS = {v: k.lower() for k, v in _names(_ffi.emolip_kind, "EMOLIP_KIND_").items()}
SOURCES = {v: k.lower() for k, v in _names(_ffi.emolip_source, "EMOLIP_SOURCE_").items()}


class EmolipError(Exception):
    """An error reported by the library (or found by the binding before the call).

    ``status`` is the library's status code (a :class:`Status` when it is one
    of the list), ``message`` the library's text, for loaders
    ``"file:line: message"``.
    """

    def __init__(self, status, message=None):
        try:
            status = Status(status)
        except ValueError:
            pass
        if not message:
            message = status_text(status)
        super().__init__(message)
        self.status = status
        self.message = message

    def __str__(self):
        return self.message

    def __repr__(self):
        name = self.status.name if isinstance(self.status, Status) else str(self.status)
        return "EmolipError(%s, %r)" % (name, self.message)


class FallbackWarning(UserWarning):
    """A phoneme symbol the language table does not list, or whose viseme the
    database lacks: the engine took a fallback viseme (not an error)."""


def status_text(status):
    try:
        text = lib().emolip_status_str(int(status))
    except OSError:
        text = None
    return text.decode("utf-8", "replace") if text else "status %d" % int(status)


def decode(raw):
    return raw.decode("utf-8", "replace") if raw else ""


def encode(text, what):
    """str or path -> NUL-terminated bytes for the library."""
    if isinstance(text, bytes):
        data = text
    elif isinstance(text, os.PathLike):
        data = os.fsencode(text)
    elif isinstance(text, str):
        data = text.encode("utf-8")
    else:
        raise TypeError("%s must be a str, not %s" % (what, type(text).__name__))
    if b"\0" in data:
        raise EmolipError(Status.ERR_ARG, "%s contains a NUL character" % what)
    return data


def call_loader(fn, out, *args):
    """Runs a loader fn(out, *args, err, errcap); raises EmolipError with the
    loader's "file:line: message" on failure."""
    err = ctypes.create_string_buffer(ERRCAP)
    status = fn(ctypes.byref(out), *args, err, ERRCAP)
    if status < 0:
        raise EmolipError(status, decode(err.value))
    if not out:
        raise EmolipError(Status.ERR_NOMEM, "the library returned no object")
    return out


# ---- where the shipped data lives ----

def _cmake_source_dir(build_dir):
    """The source directory of a CMake build tree, from its CMakeCache.txt."""
    try:
        with open(os.path.join(build_dir, "CMakeCache.txt"), encoding="utf-8",
                  errors="replace") as f:
            for line in f:
                if line.startswith("emolip_SOURCE_DIR:"):
                    return line.split("=", 1)[1].strip()
    except OSError:
        pass
    return None


def _library_dir():
    name = getattr(lib(), "_name", None)
    if name and os.path.dirname(name):
        return os.path.dirname(os.path.abspath(name))
    return None


def data_dirs():
    """Directories that may hold default.emodb, in the order they are tried:
    $EMOLIP_DATA_DIR, then the library's neighbourhood (an install's
    share/emolip, a build tree's source), then the source tree holding this
    package, then the usual install prefixes."""
    out = []
    env = os.environ.get(DATA_ENV)
    if env:
        out.append(env)
    try:
        libdir = _library_dir()
    except OSError:
        libdir = None
    if libdir:
        out.append(os.path.join(os.path.dirname(libdir), "share", "emolip"))
        out.append(libdir)
        src = _cmake_source_dir(libdir)
        if src:
            out.append(os.path.join(src, "data"))
    root = _ffi._source_root()
    if root:
        out.append(os.path.join(root, "data"))
    out.extend(["/usr/local/share/emolip", "/usr/share/emolip"])
    seen, unique = set(), []
    for d in out:
        d = os.path.abspath(d)
        if d not in seen:
            seen.add(d)
            unique.append(d)
    return unique


def find_data_file(*parts, alternatives=()):
    """The first existing file data_dir/parts (or data_dir/alternative for
    each alternative relative path) over data_dirs(); None if there is none."""
    for d in data_dirs():
        for rel in (os.path.join(*parts),) + tuple(alternatives):
            path = os.path.join(d, rel)
            if os.path.isfile(path):
                return path
    return None


def data_listing(subdir, suffix, alternatives=()):
    """Names (file names without suffix) found in subdir of the data dirs."""
    names = set()
    for d in data_dirs():
        for rel in (subdir,) + tuple(alternatives):
            try:
                entries = os.listdir(os.path.join(d, rel))
            except OSError:
                continue
            names.update(e[:-len(suffix)] for e in entries if e.endswith(suffix))
    return sorted(names)


class Cache:
    """A small thread-safe memo for the default database and named tables."""

    def __init__(self):
        self._lock = threading.Lock()
        self._items = {}

    def get(self, key, make):
        with self._lock:
            if key not in self._items:
                self._items[key] = make()
            return self._items[key]
