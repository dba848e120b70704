"""Student copies of the notebooks, as nbgrader releases them (``ppbook exercises --release DIR``).

A solution in a teacher's notebook stands between ``### BEGIN SOLUTION`` and ``### END SOLUTION``
(nbgrader's markers); the student copy replaces each such block with ``raise NotImplementedError``
at the block's indentation, so the exercise's function exists but is not written yet, its grading
cell (``ppbook.exercises.check``) reports "not done yet", and the notebook still runs with no error.
Outputs are cleared; each copy is written atomically.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from ..errors import ParameterError, PPBookFileNotFoundError, require
from ..files import atomic_write

BEGIN, END = "### BEGIN SOLUTION", "### END SOLUTION"
STUB = "raise NotImplementedError  # YOUR CODE HERE"


def strip_solutions(source: str) -> str:
    """``source`` with every solution block replaced by :data:`STUB` at its indentation.

    Parameters
    ----------
    source : str
        A code cell's source.

    >>> print(strip_solutions("def f(x):\\n    ### BEGIN SOLUTION\\n    return x\\n    ### END SOLUTION"))
    def f(x):
        raise NotImplementedError  # YOUR CODE HERE
    """
    out, inside, indent = [], False, ""
    for number, line in enumerate(source.split("\n"), 1):
        stripped = line.strip()
        if stripped == BEGIN:
            require(not inside, f"line {number}: {BEGIN} inside another solution block",
                    ParameterError)
            inside, indent = True, line[: len(line) - len(line.lstrip())]
            out.append(indent + STUB)
        elif stripped == END:
            require(inside, f"line {number}: {END} without {BEGIN}", ParameterError)
            inside = False
        elif not inside:
            out.append(line)
    require(not inside, f"{BEGIN} without {END}", ParameterError)
    return "\n".join(out)


def release_notebook(path, out_dir) -> Path:
    """Write the student copy of notebook ``path`` into ``out_dir``; returns its path.

    Parameters
    ----------
    path : str or path-like
        A teacher's notebook (.ipynb).
    out_dir : str or path-like
        Folder of the student copies (created).
    """
    path = Path(path)
    if not path.is_file():
        raise PPBookFileNotFoundError(f"notebook {str(path)!r} does not exist; check the path")
    try:
        nb = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ParameterError(f"{path} is not a notebook (invalid JSON: {exc})") from exc
    for cell in nb.get("cells", []):
        if cell.get("cell_type") != "code":
            continue
        source = "".join(cell.get("source", []))
        try:
            stripped = strip_solutions(source)
        except ParameterError as exc:
            raise ParameterError(f"{path.name}: {exc}") from None
        cell["source"] = stripped.splitlines(keepends=True)
        cell["outputs"], cell["execution_count"] = [], None
    target = Path(out_dir) / path.name
    text = json.dumps(nb, indent=1, ensure_ascii=False) + "\n"
    return atomic_write(target, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def release(notebooks_dir, out_dir) -> list[Path]:
    """Student copies of every numbered notebook (``NN_*.ipynb``) of ``notebooks_dir``.

    Parameters
    ----------
    notebooks_dir : str or path-like
        The teacher's notebooks.
    out_dir : str or path-like
        Where the copies go (must not be ``notebooks_dir`` itself).
    """
    src, dst = Path(notebooks_dir), Path(out_dir)
    if not src.is_dir():
        raise PPBookFileNotFoundError(f"notebook folder {str(src)!r} does not exist")
    require(src.resolve() != dst.resolve(),
            "the student copies must go to another folder than the teacher's notebooks",
            ParameterError)
    notebooks = sorted(p for p in src.glob("*.ipynb") if re.match(r"\d\d_", p.name))
    require(notebooks, f"{src} holds no numbered notebooks (NN_name.ipynb)", ParameterError)
    return [release_notebook(p, dst) for p in notebooks]
