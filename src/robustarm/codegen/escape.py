"""Text from a user's files into generated C: one function per position, none escapable.

An experiment's name and notes, a URDF's joint and link names — anything a shared file brings —
reaches the generated ``.h``/``.c`` only through these three:

* :func:`comment_text`: inside a ``/* … */`` comment. What could end the comment or start a line
  of its own is rendered as visible text instead: ``*/`` and ``/*`` lose their adjacency, line
  breaks of every kind (LF, CR, VT, FF, NEL, U+2028/2029), backslashes (a backslash-newline
  splices lines before comments are parsed), trigraphs (``??/`` is a backslash in C89 and under
  ``-trigraphs``), control and format characters (bidirectional overrides included: the text
  shown is the text compiled) become ``<U+XXXX>``.
* :func:`string_literal`: a ``"…"`` literal of printable ASCII, everything else as octal escapes
  (never hex: ``\\x`` takes every following hex digit).
* :func:`identifier`: a C identifier: ``[A-Za-z][A-Za-z0-9_]*``, not a keyword of C99/C11 or
  C++, not reserved to the implementation (``_X…``, ``__``), at most :data:`IDENTIFIER_LIMIT`
  characters (31 significant initial characters are all C99 promises for external names;
  longer names keep their start and a hash of the whole, so two names stay two).

``tests/export/test_hostile.py`` feeds hostile values to every field for every law and model
family, compiles the result, and checks that the preprocessed code is the code a plain value
gives and that the object defines only the generator's symbols.
"""

from __future__ import annotations

import hashlib
import re
import unicodedata

IDENTIFIER_LIMIT = 31
_KEYWORD_LIST = """
auto break case char const continue default do double else enum extern float for goto if inline
int long register restrict return short signed sizeof static struct switch typedef union unsigned
void volatile while _Alignas _Alignof _Atomic _Bool _Complex _Generic _Imaginary _Noreturn
_Static_assert _Thread_local
alignas alignof and and_eq asm bitand bitor bool catch char16_t char32_t char8_t class compl
concept consteval constexpr constinit const_cast co_await co_return co_yield decltype delete
dynamic_cast explicit export false friend mutable namespace new noexcept not not_eq nullptr
operator or or_eq private protected public reinterpret_cast requires static_assert static_cast
template this thread_local throw true try typeid typename using virtual wchar_t xor xor_eq
"""  # C99 and C11, then C++ (the header compiles as C++ too)
_KEYWORDS = frozenset(_KEYWORD_LIST.split())
_LINE_BREAKS = frozenset("\n\r\v\f\x85\u2028\u2029")


def _visible(ch: str) -> str:
    return f"<U+{ord(ch):04X}>"


def _unsafe(ch: str) -> bool:
    """Line breaks, the backslash, and every control, format, surrogate or unassigned
    character (category C*), and separators other than the plain space (Zl, Zp, Zs ≠ ' ')."""
    if ch == " ":
        return False
    category = unicodedata.category(ch)
    return ch in _LINE_BREAKS or ch == "\\" or category[0] == "C" or category[0] == "Z"


def comment_text(text: str) -> str:
    """``text`` made safe to stand between ``/*`` and ``*/`` on one line (see the module's text)."""
    out = "".join(_visible(ch) if _unsafe(ch) else ch for ch in str(text))
    # A space between '*' and '/' either way round: spaces make no new pair, so none is left.
    out = re.sub(r"/(?=\*)", "/ ", re.sub(r"\*(?=/)", "* ", out))
    while "??" in out:  # trigraphs (??/ ??= ...) and any longer run of '?'
        out = out.replace("??", "? ?")
    return out.rstrip()


def string_literal(text: str) -> str:
    """``text`` as a C string literal (with its quotes): printable ASCII as is, but for ``"``,
    ``\\`` and ``?`` (trigraphs), which are escaped like every other byte of its UTF-8."""
    parts = []
    for byte in str(text).encode("utf-8"):
        ch = chr(byte)
        if 0x20 <= byte < 0x7F and ch not in '"\\?':
            parts.append(ch)
        else:
            parts.append(f"\\{byte:03o}")
    return '"' + "".join(parts) + '"'


def identifier(name: str) -> str:
    """``name`` as a C identifier that is no keyword and not reserved (see the module's text):
    runs of characters outside ``[A-Za-z0-9]`` become one ``_`` (none at either end: ``__``
    anywhere is reserved in C++, and the generator appends ``_init``, ``_step``, …); an empty
    name, a leading digit or a keyword gets the prefix ``c_``."""
    text = str(name)
    ident = re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_")
    if not ident or ident[0].isdigit() or ident in _KEYWORDS:
        ident = f"c_{ident}".rstrip("_")
    if len(ident) > IDENTIFIER_LIMIT:
        digest = hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()[:8]
        ident = f"{ident[: IDENTIFIER_LIMIT - 9].rstrip('_')}_{digest}"
    return ident


def is_identifier(name: str) -> bool:
    """Whether ``name`` is already what :func:`identifier` makes of it."""
    return identifier(name) == name
