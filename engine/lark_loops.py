"""Lark's lexing and LALR loops made tighter, for the long `.hand` files.

A long file is mostly Lark's loops: one turn of the contextual lexer and one of the LALR
parser per token. `QuickLexer` and `QuickParser` are the same loops with less Python in each
turn, plugged in by Lark's own hook (`_plugins`). They hand the end of the text and every
error to Lark's code, so the tokens, the results and the errors are Lark's
(`tests/test_grammars.py` compares them on broken texts). They use some of Lark's internals;
the parser falls back to Lark's own loops under a Lark series they were not tested with, or if
these cannot be imported.
"""

from __future__ import annotations

from lark import Token
from lark.exceptions import UnexpectedInput
from lark.lexer import ContextualLexer, PatternStr, UnlessCallback
from lark.parsers.lalr_analysis import Shift
from lark.parsers.lalr_interactive_parser import InteractiveParser
from lark.parsers.lalr_parser import LALR_Parser, _Parser


class QuickLexer(ContextualLexer):
    """Lark's contextual lexer, the same tokens by a tighter loop (Lark's `_plugins` hook).

    Per token, Lark's loop goes through several method calls, a line counter object and, for a
    name, a second regular expression to tell a keyword; this one matches the state's regular
    expression, counts lines inline and looks keywords up in a dict. Whatever it cannot do the
    same way (the end of the text, a character no terminal matches, a state with several
    regular expressions) it hands to Lark's own loop at that point, so the end and every error
    come out exactly as Lark makes them."""

    def lex(self, lexer_state, parser_state):
        text, end = lexer_state.text.text, lexer_state.text.end
        counter = lexer_state.line_ctr
        pos, line, line_start = counter.char_pos, counter.line, counter.line_start_pos
        lexers, plans = self.lexers, {}
        new_token = str.__new__
        while pos < end:
            lexer = lexers[parser_state.position]
            plan = plans.get(lexer)
            if plan is None:
                plan = plans[lexer] = _plan(lexer)
                if plan is None:
                    break
            match, keywords, callback, ignore, newline = plan
            m = match(text, pos, end)
            if m is None:
                break
            value, kind = m.group(0), m.lastgroup
            start, start_line, column = pos, line, pos - line_start + 1
            pos = m.end()
            if kind in newline:
                n = value.count("\n")
                if n:
                    line += n
                    line_start = start + value.rindex("\n") + 1
            if kind in keywords:
                kind = keywords[kind].get(value, kind)
            ignored = kind in ignore
            if ignored and kind not in callback:
                continue
            t = new_token(Token, value)  # Token(kind, value, start, …) without its two Python calls
            t.type, t.value, t.start_pos, t.line, t.column = kind, value, start, start_line, column
            t.end_line, t.end_column, t.end_pos = line, pos - line_start + 1, pos
            if kind in callback:
                t = callback[kind](t)
            if not ignored:
                lexer_state.last_token = t
                yield t
        counter.char_pos, counter.line, counter.line_start_pos = pos, line, line_start
        counter.column = pos - line_start + 1
        yield from super().lex(lexer_state, parser_state)


def _plan(lexer):
    """What QuickLexer needs of one state's lexer, or None where it would not lex the same."""
    mres = getattr(lexer.scanner, "_mres", ())
    if len(mres) != 1:
        return None
    keywords, callback = {}, {}
    for kind, f in lexer.callback.items():
        # A keyword is lexed as the terminal it is a word of, then renamed by Lark's
        # UnlessCallback (a second expression of literal strings): here, the same by a dict.
        literal = type(f) is UnlessCallback and not lexer.g_regex_flags and all(
            type(t.pattern) is PatternStr and not t.pattern.flags for t in f.scanner.terminals)
        if literal:
            keywords[kind] = {t.pattern.value: t.name for t in f.scanner.terminals}
        else:
            callback[kind] = f
    return mres[0].match, keywords, callback, lexer.ignore_types, lexer.newline_types


class _QuickLoop(_Parser):
    """Lark's LALR loop with its shifts and reductions inline (Lark's `feed_token` is a method
    call per token, and a Python `__hash__` and `__eq__` of the rule per reduction). A token the
    tables have no action for, and the end of the text, go to Lark's own `feed_token`, which
    raises or finishes exactly as it does in Lark's loop."""

    def parse_from_state(self, state, last_token=None):
        conf = state.parse_conf
        states, callbacks = conf.states, conf.callbacks
        if not callbacks:  # Lark's loop then keeps the children as they are
            return super().parse_from_state(state, last_token)
        state_stack, value_stack = state.state_stack, state.value_stack
        rules = {}  # id of a rule -> (its length, its callback, the name it reduces to)
        token = last_token
        try:
            for token in state.lexer.lex(state):
                kind = token.type
                while True:
                    action = states[state_stack[-1]].get(kind)
                    if action is None:
                        state.feed_token(token)  # raises UnexpectedToken as Lark's loop would
                    what, arg = action
                    if what is Shift:
                        state_stack.append(arg)
                        value_stack.append(token if kind not in callbacks else callbacks[kind](token))
                        break
                    rule = rules.get(id(arg))
                    if rule is None:
                        rule = rules[id(arg)] = (len(arg.expansion), callbacks[arg], arg.origin.name)
                    size, callback, origin = rule
                    if size:
                        children = value_stack[-size:]
                        del state_stack[-size:]
                        del value_stack[-size:]
                    else:
                        children = []
                    state_stack.append(states[state_stack[-1]][origin][1])
                    value_stack.append(callback(children))
            end = Token.new_borrow_pos("$END", "", token) if token else Token("$END", "", 0, 1, 1)
            return state.feed_token(end, True)
        except UnexpectedInput as e:
            e.interactive_parser = InteractiveParser(self, state, state.lexer)
            raise e


class QuickParser(LALR_Parser):
    """Lark's LALR parser with `_QuickLoop` (through Lark's `_plugins` hook, as QuickLexer)."""

    @classmethod
    def deserialize(cls, data, memo, callbacks, debug=False):
        inst = super().deserialize(data, memo, callbacks, debug)
        inst.parser = _QuickLoop(inst._parse_table, callbacks, debug)
        return inst


# The Lark series whose internals these loops were written against and compared with
# (tests/test_grammars.py); another series gets Lark's own loops, slower but surely Lark's.
TESTED_LARK = ("1.3.",)

# The `_plugins` option that puts both loops in a parser.
PLUGINS = {"ContextualLexer": QuickLexer, "LALR_Parser": QuickParser}


def plugins() -> dict:
    """PLUGINS under a tested Lark, else none."""
    import lark

    return PLUGINS if lark.__version__.startswith(TESTED_LARK) else {}
