"""An Agg canvas that keeps the text it has laid out and the glyphs it has rasterised.

An explorer redraws the same strings (tick labels, legends, titles) on every slider move; plain
Agg lays each string out with libraqm and rasterises each glyph with FreeType every time (about
a third of a redraw). :class:`TextCachingCanvas` draws exactly the same pixels: a string's
layout is kept per font, size and dpi; a glyph's coverage bitmap per glyph, size, rotation and
sub-pixel phase (the 1/64 px FreeType works in), moved by whole pixels, which FreeType's
integer rasteriser renders identically. Only plain text is cached (mathtext and TeX go through
Agg as before); tests/test_widgets.py compares the two canvases pixel for pixel.

:class:`PngCanvas` adds a PNG writer (:func:`png_bytes`) to it, for the notebooks' inline
figures (:func:`ppbook.plots.inline_figures`): the pixels, size, dpi and text of Agg's PNG,
written without Pillow's row filters. This module is a matplotlib backend module for saving
(``fig.savefig(..., backend="module://ppbook.widgets._agg")``), its ``FigureCanvas`` being
:class:`PngCanvas`.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg, get_hinting_flag
from matplotlib.ft2font import FT2Font

GLYPH_BY_GLYPH = all(hasattr(FT2Font, name) for name in ("_layout", "_render_glyph", "_set_transform"))
"""Whether this matplotlib's Agg draws text glyph by glyph (3.11 on), as the cache does; with
an older one plain Agg draws the text."""

MAX_ENTRIES = 20_000
"""Entries each cache holds before it is emptied (a few MB of glyph bitmaps at most)."""

_layouts: dict = {}   # (font, size, dpi, string, ...) -> glyphs laid out
_glyphs: dict = {}    # (font, size, dpi, glyph, angle, sub-pixel phase, ...) -> bitmap
_heights: dict = {}   # (font properties, dpi) -> ascent, descent, line gap
_extents: dict = {}   # (font files, size, dpi, string, hinting) -> width, height, descent
_RENDER_MODES = {}    # antialiased -> FreeType render mode
if GLYPH_BY_GLYPH:
    from matplotlib.ft2font import RenderMode

    _RENDER_MODES = {True: RenderMode.NORMAL, False: RenderMode.MONO}


def _layout(font, size, dpi, s, flags, features, language):
    """(font, glyph index, x, y [px]) of each glyph of ``s`` in ``font`` at ``size`` [pt] and
    ``dpi``, laid out once."""
    key = (id(font), size, dpi, s, flags, features, language)
    kept = _layouts.get(key)
    if kept is None:
        if len(_layouts) >= MAX_ENTRIES:
            _layouts.clear()
        items = font._layout(s, flags=flags, features=features, language=language)
        kept = _layouts[key] = (font, tuple((i.ft_object, i.glyph_index, i.x, i.y) for i in items))
    return kept[1]          # (the font is kept too, so its id is never reused)


def _height_metrics(prop, dpi):
    """What :meth:`matplotlib.text.Text._get_layout` reads from the OS/2 or hhea table."""
    from matplotlib.font_manager import fontManager, get_font

    font = get_font(fontManager._find_fonts_by_props(prop))
    for table_name, gap, ascent, descent in (
            ("OS/2", "sTypoLineGap", "sTypoAscender", "sTypoDescender"),
            ("hhea", "lineGap", "ascent", "descent")):
        table = font.get_sfnt_table(table_name)
        if table is None:
            continue
        scale = 1 / font.get_sfnt_table("head")["unitsPerEm"] * prop.get_size_in_points() * dpi / 72
        return table[ascent] * scale, -table[descent] * scale, table[gap] * scale
    return None, None, None


class TextCachingRenderer(RendererAgg):
    """:class:`~matplotlib.backends.backend_agg.RendererAgg` whose plain text reuses layouts
    and glyph bitmaps (same pixels, see the module docstring)."""

    def _get_font_height_metrics(self, prop):
        """(ascent, descent, line gap) [px] of ``prop``'s font, as :class:`matplotlib.text.Text`
        reads them from the font's tables for every layout, read once per font and dpi."""
        key = (hash(prop), self.dpi)
        metrics = _heights.get(key)
        if metrics is None:
            if len(_heights) >= MAX_ENTRIES:
                _heights.clear()
            metrics = _heights[key] = _height_metrics(prop, self.dpi)
        return metrics

    def get_text_width_height_descent(self, s, prop, ismath):
        """Width, height and descent [px] of the string ``s`` as RendererAgg measures it,
        measured once per font, size, dpi and string (plain text; mathtext and TeX as Agg)."""
        if ismath or not GLYPH_BY_GLYPH:
            return super().get_text_width_height_descent(s, prop, ismath)
        from matplotlib.font_manager import fontManager

        key = (tuple(fontManager._find_fonts_by_props(prop)), prop.get_size_in_points(),
               self.dpi, s, get_hinting_flag())
        extent = _extents.get(key)
        if extent is None:
            if len(_extents) >= MAX_ENTRIES:
                _extents.clear()
            extent = _extents[key] = super().get_text_width_height_descent(s, prop, ismath)
        return extent

    def draw_text(self, gc, x, y, s, prop, angle, ismath=False, mtext=None):
        """Draw the string ``s`` at (x, y) [px, y downwards] as RendererAgg does."""
        global GLYPH_BY_GLYPH
        if ismath or not GLYPH_BY_GLYPH:
            return super().draw_text(gc, x, y, s, prop, angle, ismath, mtext)
        try:
            return self._draw_cached_text(gc, x, y, s, prop, angle, mtext)
        except (AttributeError, TypeError, ValueError):
            # matplotlib's private text internals changed: plain Agg from now on
            GLYPH_BY_GLYPH = False
            return super().draw_text(gc, x, y, s, prop, angle, ismath, mtext)

    def _draw_cached_text(self, gc, x, y, s, prop, angle, mtext):
        """:meth:`draw_text` of plain text through the layout and glyph caches."""
        font = self._prepare_font(prop)
        size, flags = prop.get_size_in_points(), get_hinting_flag()
        items = _layout(font, size, self.dpi, s, flags,
                        mtext.get_fontfeatures() if mtext is not None else None,
                        mtext.get_language() if mtext is not None else None)
        cos, sin = math.cos(math.radians(angle)), math.sin(math.radians(angle))
        matrix = (0x10000 * np.array([[cos, -sin], [sin, cos]])).round().astype(int)
        antialiased = gc.get_antialiased()
        height = self.height
        for ft_object, glyph_index, dx, dy in items:
            px = round(0x40 * (x + dx * cos - dy * sin))
            py = round(0x40 * (height - y + dx * sin + dy * cos))
            key = (id(ft_object), size, self.dpi, glyph_index, angle, px & 63, py & 63, flags,
                   antialiased)
            glyph = _glyphs.get(key)
            if glyph is None:
                if len(_glyphs) >= MAX_ENTRIES:
                    _glyphs.clear()
                ft_object.set_size(size, self.dpi)
                ft_object._set_transform(matrix, [px & 63, py & 63])
                bitmap = ft_object._render_glyph(
                    glyph_index, flags, _RENDER_MODES[antialiased])
                buffer = np.array(bitmap.buffer)
                if not antialiased:
                    buffer *= 0xff
                glyph = _glyphs[key] = (buffer, bitmap.left, bitmap.top, ft_object)
            buffer, left, top, _ = glyph
            self._renderer.draw_text_image(buffer, left + (px >> 6),
                                           int(height) - (top + (py >> 6)) + buffer.shape[0], 0, gc)


class TextCachingCanvas(FigureCanvasAgg):
    """:class:`~matplotlib.backends.backend_agg.FigureCanvasAgg` drawing with
    :class:`TextCachingRenderer`."""

    def get_renderer(self):
        """The canvas's renderer, made again when the figure's pixel size or dpi changed."""
        w, h = self.get_width_height(physical=True)
        key = w, h, self.figure.dpi
        if self._lastKey != key:
            self.renderer = TextCachingRenderer(w, h, self.figure.dpi)
            self._lastKey = key
        return self.renderer


class PngCanvas(TextCachingCanvas):
    """:class:`TextCachingCanvas` writing its PNGs with :func:`png_bytes`: the same pixels
    (RGBA), size, dpi (pHYs) and text (``Software``, metadata) as Agg's PNG through Pillow,
    in about half the time (Pillow tries five row filters a row)."""

    def print_png(self, filename_or_obj, *, metadata=None, pil_kwargs=None, **_):
        """Write the figure to a PNG file or file object, as
        :meth:`~matplotlib.backends.backend_agg.FigureCanvasAgg.print_png` does (Pillow's own
        options, ``pil_kwargs``, go to Pillow)."""
        import matplotlib
        from matplotlib import cbook

        text = {"Software": f"Matplotlib version{matplotlib.__version__}, https://matplotlib.org/",
                **(metadata or {})}
        text = {k: v for k, v in text.items() if v is not None}
        if pil_kwargs is not None or not all(_latin1(k) and _latin1(v) for k, v in text.items()):
            return super().print_png(filename_or_obj, metadata=metadata, pil_kwargs=pil_kwargs)
        FigureCanvasAgg.draw(self)
        data = png_bytes(np.asarray(self.buffer_rgba()), level=PNG_LEVEL, dpi=self.figure.dpi,
                         text=text)
        with cbook.open_file_cm(filename_or_obj, "wb") as file:
            file.write(data)


FigureCanvas = PngCanvas
"""The canvas matplotlib uses when this module is named as a backend."""

PNG_LEVEL = 6
"""zlib level of :class:`PngCanvas`'s PNGs: unfiltered rows at level 6 are no larger than
Pillow's (the notebooks' figures: 11-22 % smaller) and written in about half its time."""


def _latin1(value):
    try:
        value.encode("latin-1")
    except (AttributeError, UnicodeEncodeError):
        return False
    return True


def png_bytes(pixels, *, level=1, dpi=None, text=None):
    """PNG bytes of an (H, W, 3) RGB or (H, W, 4) RGBA uint8 image: rows unfiltered, zlib at
    ``level`` (1: fast), ``dpi`` [pixels per inch] in a pHYs chunk as Pillow writes it, and
    ``text`` (a dict of latin-1 strings) in tEXt chunks.

    For figures (flat colours, thin lines) this is about the size of Pillow's PNG and about 3x
    faster to write (Pillow tries five row filters a row).
    """
    import struct
    import zlib

    height, width, channels = pixels.shape
    rows = np.zeros((height, 1 + channels * width), np.uint8)       # filter byte 0: none
    rows[:, 1:] = pixels.reshape(height, channels * width)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    colour_type = {3: 2, 4: 6}[channels]
    head = [chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0))]
    for key, value in (text or {}).items():
        head.append(chunk(b"tEXt", key.encode("latin-1") + b"\0" + value.encode("latin-1")))
    if dpi is not None:
        per_metre = int(dpi / 0.0254 + 0.5)
        head.append(chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)))
    return (b"\x89PNG\r\n\x1a\n" + b"".join(head)
            + chunk(b"IDAT", zlib.compress(rows.tobytes(), level)) + chunk(b"IEND", b""))
