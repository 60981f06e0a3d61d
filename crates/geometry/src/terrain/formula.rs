//! A terrain z = h(x, y) given as a formula string, parsed once and evaluated over dual numbers.
//!
//! Grammar (precedence low to high; `^` is right-associative and binds tighter than unary minus,
//! so `-x^2 = -(x^2)`):
//! ```text
//! expr  := term (('+' | '-') term)*
//! term  := unary (('*' | '/') unary)*
//! unary := ('-' | '+') unary | power
//! power := atom ('^' unary)?
//! atom  := number | 'x' | 'y' | 'pi' | 'e' | func '(' expr ')' | '(' expr ')'
//! func  := sin cos tan exp ln sqrt sinh cosh tanh atan
//! ```
//! `abs` is rejected on purpose: it is not differentiable at 0, and the contact equations need
//! curvature (write `sqrt(x^2 + 1e-4)` for a smooth version). Points where the formula is not
//! finite (`ln` of a non-positive number, …) are reported as errors by the geometry queries.

use crate::GeometryError;
use crate::surface::{CurvatureBounds, HeightField, Scalar};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Func {
    Sin,
    Cos,
    Tan,
    Exp,
    Ln,
    Sqrt,
    Sinh,
    Cosh,
    Tanh,
    Atan,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

#[derive(Clone, Debug, PartialEq)]
enum Expr {
    Num(f64),
    X,
    Y,
    Neg(Box<Expr>),
    Bin(BinOp, Box<Expr>, Box<Expr>),
    PowI(Box<Expr>, i32),
    PowF(Box<Expr>, f64),
    Pow(Box<Expr>, Box<Expr>),
    Call(Func, Box<Expr>),
}

impl Expr {
    fn eval<D: Scalar>(&self, x: D, y: D) -> D {
        match self {
            Expr::Num(c) => x * 0.0 + *c,
            Expr::X => x,
            Expr::Y => y,
            Expr::Neg(a) => -a.eval(x, y),
            Expr::Bin(op, a, b) => {
                let (a, b) = (a.eval(x, y), b.eval(x, y));
                match op {
                    BinOp::Add => a + b,
                    BinOp::Sub => a - b,
                    BinOp::Mul => a * b,
                    BinOp::Div => a / b,
                }
            }
            Expr::PowI(a, n) => a.eval(x, y).powi(*n),
            Expr::PowF(a, p) => a.eval(x, y).powf(*p),
            // a^b = exp(b ln a): defined for a > 0 only; elsewhere NaN, reported by the caller.
            Expr::Pow(a, b) => (b.eval(x, y) * a.eval(x, y).ln()).exp(),
            Expr::Call(f, a) => {
                let a = a.eval(x, y);
                match f {
                    Func::Sin => a.sin(),
                    Func::Cos => a.cos(),
                    Func::Tan => a.tan(),
                    Func::Exp => a.exp(),
                    Func::Ln => a.ln(),
                    Func::Sqrt => a.sqrt(),
                    Func::Sinh => a.sinh(),
                    Func::Cosh => a.cosh(),
                    Func::Tanh => a.tanh(),
                    Func::Atan => a.atan(),
                }
            }
        }
    }
}

/// The deepest nesting of parentheses, signs, powers and calls a formula may have: the parser,
/// the evaluation and the drop of the tree all recurse once per level, so a bound keeps a
/// hostile formula from overflowing the stack. Formulas off a paper nest a handful of levels.
pub const MAX_FORMULA_NESTING: usize = 64;

/// The longest formula accepted, in characters. A chain of sums `x + x + …` builds a tree one
/// level deeper per term, so the length bounds that depth as the nesting limit bounds the rest.
pub const MAX_FORMULA_CHARS: usize = 2000;

struct Parser<'a> {
    chars: Vec<char>,
    pos: usize,
    depth: usize,
    _src: &'a str,
}

fn err(position: usize, reason: impl Into<String>) -> GeometryError {
    GeometryError::Formula {
        position,
        reason: reason.into(),
    }
}

impl<'a> Parser<'a> {
    fn new(src: &'a str) -> Self {
        Parser {
            chars: src.chars().collect(),
            pos: 0,
            depth: 0,
            _src: src,
        }
    }

    fn skip_ws(&mut self) {
        while self.pos < self.chars.len() && self.chars[self.pos].is_whitespace() {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<char> {
        self.skip_ws();
        self.chars.get(self.pos).copied()
    }

    fn expr(&mut self) -> Result<Expr, GeometryError> {
        let mut lhs = self.term()?;
        while let Some(c @ ('+' | '-')) = self.peek() {
            self.pos += 1;
            let rhs = self.term()?;
            let op = if c == '+' { BinOp::Add } else { BinOp::Sub };
            lhs = Expr::Bin(op, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }

    fn term(&mut self) -> Result<Expr, GeometryError> {
        let mut lhs = self.unary()?;
        while let Some(c @ ('*' | '/')) = self.peek() {
            self.pos += 1;
            let rhs = self.unary()?;
            let op = if c == '*' { BinOp::Mul } else { BinOp::Div };
            lhs = Expr::Bin(op, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }

    /// Every level of nesting passes through here (a paren's or call's expression, a sign, an
    /// exponent), so this is where the depth is counted.
    fn unary(&mut self) -> Result<Expr, GeometryError> {
        if self.depth >= MAX_FORMULA_NESTING {
            return Err(err(
                self.pos,
                format!("nested deeper than {MAX_FORMULA_NESTING} levels"),
            ));
        }
        self.depth += 1;
        let e = self.signed();
        self.depth -= 1;
        e
    }

    fn signed(&mut self) -> Result<Expr, GeometryError> {
        match self.peek() {
            Some('-') => {
                self.pos += 1;
                Ok(Expr::Neg(Box::new(self.unary()?)))
            }
            Some('+') => {
                self.pos += 1;
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Expr, GeometryError> {
        let base = self.atom()?;
        if self.peek() != Some('^') {
            return Ok(base);
        }
        self.pos += 1;
        let exponent = self.unary()?;
        Ok(match constant(&exponent) {
            Some(p) if p.fract() == 0.0 && p.abs() <= 64.0 => Expr::PowI(Box::new(base), p as i32),
            Some(p) => Expr::PowF(Box::new(base), p),
            None => Expr::Pow(Box::new(base), Box::new(exponent)),
        })
    }

    fn atom(&mut self) -> Result<Expr, GeometryError> {
        let start = {
            self.skip_ws();
            self.pos
        };
        match self.peek() {
            None => Err(err(start, "unexpected end of formula")),
            Some('(') => {
                self.pos += 1;
                let e = self.expr()?;
                self.expect(')')?;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(start),
            Some(c) if c.is_ascii_alphabetic() => {
                while self.pos < self.chars.len()
                    && (self.chars[self.pos].is_ascii_alphanumeric() || self.chars[self.pos] == '_')
                {
                    self.pos += 1;
                }
                let name: String = self.chars[start..self.pos].iter().collect();
                self.identifier(&name, start)
            }
            Some(c) => Err(err(start, format!("unexpected character '{c}'"))),
        }
    }

    fn identifier(&mut self, name: &str, start: usize) -> Result<Expr, GeometryError> {
        let func = match name {
            "x" => return Ok(Expr::X),
            "y" => return Ok(Expr::Y),
            "pi" => return Ok(Expr::Num(std::f64::consts::PI)),
            "e" => return Ok(Expr::Num(std::f64::consts::E)),
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "exp" => Func::Exp,
            "ln" => Func::Ln,
            "sqrt" => Func::Sqrt,
            "sinh" => Func::Sinh,
            "cosh" => Func::Cosh,
            "tanh" => Func::Tanh,
            "atan" => Func::Atan,
            "abs" => {
                return Err(err(
                    start,
                    "abs is not smooth at 0 (no curvature); use e.g. sqrt(x^2 + 1e-4)",
                ));
            }
            _ => {
                return Err(err(
                    start,
                    format!("unknown name '{name}' (variables are x, y)"),
                ));
            }
        };
        self.expect('(')?;
        let arg = self.expr()?;
        self.expect(')')?;
        Ok(Expr::Call(func, Box::new(arg)))
    }

    fn number(&mut self, start: usize) -> Result<Expr, GeometryError> {
        let n = self.chars.len();
        while self.pos < n && (self.chars[self.pos].is_ascii_digit() || self.chars[self.pos] == '.')
        {
            self.pos += 1;
        }
        // Exponent part: 1e-3, 2E+4.
        if self.pos < n && (self.chars[self.pos] == 'e' || self.chars[self.pos] == 'E') {
            let save = self.pos;
            self.pos += 1;
            if self.pos < n && (self.chars[self.pos] == '+' || self.chars[self.pos] == '-') {
                self.pos += 1;
            }
            if self.pos < n && self.chars[self.pos].is_ascii_digit() {
                while self.pos < n && self.chars[self.pos].is_ascii_digit() {
                    self.pos += 1;
                }
            } else {
                self.pos = save;
            }
        }
        let text: String = self.chars[start..self.pos].iter().collect();
        text.parse::<f64>()
            .map(Expr::Num)
            .map_err(|_| err(start, format!("invalid number '{text}'")))
    }

    fn expect(&mut self, c: char) -> Result<(), GeometryError> {
        match self.peek() {
            Some(d) if d == c => {
                self.pos += 1;
                Ok(())
            }
            Some(d) => Err(err(self.pos, format!("expected '{c}', found '{d}'"))),
            None => Err(err(
                self.pos,
                format!("expected '{c}', found end of formula"),
            )),
        }
    }
}

/// Folds a constant sub-expression (used for exponents): its value if it has no variables.
fn constant(e: &Expr) -> Option<f64> {
    fn has_vars(e: &Expr) -> bool {
        match e {
            Expr::Num(_) => false,
            Expr::X | Expr::Y => true,
            Expr::Neg(a) | Expr::PowI(a, _) | Expr::PowF(a, _) | Expr::Call(_, a) => has_vars(a),
            Expr::Bin(_, a, b) | Expr::Pow(a, b) => has_vars(a) || has_vars(b),
        }
    }
    (!has_vars(e)).then(|| e.eval(0.0, 0.0))
}

/// A height field given by a formula in x and y \[m\].
#[derive(Clone, Debug, PartialEq)]
pub struct FormulaTerrain {
    source: String,
    expr: Expr,
}

impl FormulaTerrain {
    /// Parses `formula`; errors name the 0-based character position.
    pub fn parse(formula: &str) -> Result<Self, GeometryError> {
        let n = formula.chars().count();
        if n > MAX_FORMULA_CHARS {
            return Err(err(
                MAX_FORMULA_CHARS,
                format!(
                    "the formula has {n} characters, more than the {MAX_FORMULA_CHARS} accepted"
                ),
            ));
        }
        let mut p = Parser::new(formula);
        let expr = p.expr()?;
        if let Some(c) = p.peek() {
            return Err(err(
                p.pos,
                format!("unexpected '{c}' after a complete expression"),
            ));
        }
        Ok(FormulaTerrain {
            source: formula.to_string(),
            expr,
        })
    }

    /// The formula as written.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Evaluates the height at one point (plain f64).
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        self.expr.eval(x, y)
    }
}

impl HeightField for FormulaTerrain {
    fn name(&self) -> &'static str {
        "formula"
    }
    fn height<D: Scalar>(&self, x: D, y: D) -> D {
        self.expr.eval(x, y)
    }
    /// Unknown for an arbitrary formula: the relative curvature is checked at run time only.
    fn curvature_bounds(&self) -> Option<CurvatureBounds> {
        None
    }
}
