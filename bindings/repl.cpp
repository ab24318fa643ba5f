// The interactive REPL, after the standalone lua's: an expression prints its values,
// incomplete input continues on the next line, errors print a traceback, Ctrl-C stops the
// running chunk (and a running sim:run at its next step) and returns to the prompt.
#include <editline/readline.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bindings/interpreter.hpp"

namespace hemo::app {

namespace {

class LineReader {
 public:
  LineReader() : tty_(isatty(STDIN_FILENO)) {
    if (tty_) {
      const char* home = std::getenv("HOME");
      if (home) history_ = std::string(home) + "/.hemodpd_history";
      using_history();
      if (!history_.empty()) read_history(history_.c_str());
    }
  }
  ~LineReader() {
    if (tty_ && !history_.empty()) write_history(history_.c_str());
  }
  bool tty() const { return tty_; }

  // One line without its newline; false at end of input.
  bool read(const char* prompt, std::string& line) {
    if (tty_) {
      char* text = readline(prompt);
      if (!text) return false;
      line = text;
      std::free(text);
      return true;
    }
    line.clear();
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, stdin)) {
      line += buffer;
      if (!line.empty() && line.back() == '\n') {
        line.pop_back();
        return true;
      }
    }
    return !line.empty();
  }

  void remember(const std::string& chunk) {
    if (tty_ && !chunk.empty()) add_history(chunk.c_str());
  }

 private:
  bool tty_;
  std::string history_;
};

// True when the load failed only because the chunk is not finished yet.
bool incomplete(lua_State* L, int status) {
  if (status != LUA_ERRSYNTAX) return false;
  size_t length;
  const char* msg = lua_tolstring(L, -1, &length);
  const char* eof = "<eof>";
  size_t eofLength = std::strlen(eof);
  if (length >= eofLength && std::strcmp(msg + length - eofLength, eof) == 0) {
    lua_pop(L, 1);
    return true;
  }
  return false;
}

// Reads one complete chunk and compiles it; returns the load status, or -1 at end of input.
int readChunk(lua_State* L, LineReader& reader) {
  std::string line;
  if (!reader.read("> ", line)) return -1;
  if (!line.empty() && line[0] == '=') line = "return " + line.substr(1);
  // first as an expression, so that its value prints
  std::string expression = "return " + line + ";";
  if (luaL_loadbuffer(L, expression.data(), expression.size(), "=stdin") == LUA_OK) {
    reader.remember(line);
    return LUA_OK;
  }
  lua_pop(L, 1);
  std::string chunk = line;
  while (true) {
    int status = luaL_loadbuffer(L, chunk.data(), chunk.size(), "=stdin");
    if (!incomplete(L, status)) {
      reader.remember(chunk);
      return status;
    }
    if (!reader.read(">> ", line)) {
      luaL_loadbuffer(L, chunk.data(), chunk.size(), "=stdin");  // report the real error
      return LUA_ERRSYNTAX;
    }
    chunk += "\n" + line;
  }
}

void printResults(lua_State* L) {
  int n = lua_gettop(L);
  if (n == 0) return;
  luaL_checkstack(L, LUA_MINSTACK, "too many results to print");
  lua_getglobal(L, "print");
  lua_insert(L, 1);
  if (lua_pcall(L, n, 0, 0) != LUA_OK) reportError(L);
}

}  // namespace

void runRepl(lua_State* L) {
  LineReader reader;
  if (reader.tty()) {
    lua_getglobal(L, "require");
    lua_pushstring(L, "hemodpd");
    if (lua_pcall(L, 1, 1, 0) == LUA_OK) {
      lua_getfield(L, -1, "version");
      std::printf("hemodpd %s (%s); the module is loaded as 'hd'. Ctrl-D quits.\n",
                  lua_tostring(L, -1), LUA_RELEASE);
      lua_pop(L, 1);
      lua_setglobal(L, "hd");
    } else {
      reportError(L);
    }
  } else {
    // piped sessions see the same 'hd' global, quietly
    luaL_dostring(L, "hd = require 'hemodpd'");
  }
  lua_settop(L, 0);
  while (true) {
    int status = readChunk(L, reader);
    if (status == -1) break;
    if (status == LUA_OK) status = protectedRun(L, 0, LUA_MULTRET);
    if (status == LUA_OK) printResults(L);
    else reportError(L);
    lua_settop(L, 0);
    std::fflush(stdout);
  }
  if (reader.tty()) std::printf("\n");
}

}  // namespace hemo::app
