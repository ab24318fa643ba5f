// The interactive REPL, after the standalone lua's: an expression prints its values,
// incomplete input continues on the next line, errors print a traceback, Ctrl-C stops the
// running chunk (and a running sim:run at its next step) and returns to the prompt.
#include <editline/readline.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bindings/interpreter.hpp"

namespace hemo::app {

namespace {

// Tab completion: the word before the cursor (names with '.' and ':') goes to the module's
// hd.complete, which knows globals, tables, and the methods and fields of hemodpd objects.
lua_State* completionState = nullptr;
std::vector<std::string> completionMatches;

char* nextMatch(const char*, int state) {
  static size_t next = 0;
  if (state == 0) next = 0;
  if (next >= completionMatches.size()) return nullptr;
  return strdup(completionMatches[next++].c_str());
}

char** completeWord(const char* text, int, int) {
  rl_attempted_completion_over = 1;  // no file names
  completionMatches.clear();
  lua_State* L = completionState;
  if (!L) return nullptr;
  const int top = lua_gettop(L);
  lua_getglobal(L, "package");
  if (lua_istable(L, -1) && lua_getfield(L, -1, "loaded") == LUA_TTABLE &&
      lua_getfield(L, -1, "hemodpd") == LUA_TTABLE) {
    lua_pushstring(L, "complete");
    lua_rawget(L, -2);
    lua_pushstring(L, text);
    if (lua_pcall(L, 1, 1, 0) == LUA_OK && lua_istable(L, -1)) {
      for (lua_Integer k = 1; k <= static_cast<lua_Integer>(lua_rawlen(L, -1)); ++k) {
        if (lua_rawgeti(L, -1, k) == LUA_TSTRING)
          completionMatches.emplace_back(lua_tostring(L, -1));
        lua_pop(L, 1);
      }
    }
  }
  lua_settop(L, top);
  if (completionMatches.empty()) return nullptr;
  return rl_completion_matches(text, nextMatch);
}

class LineReader {
 public:
  LineReader() : tty_(isatty(STDIN_FILENO)) {
    if (tty_) {
      const char* home = std::getenv("HOME");
      if (home) history_ = std::string(home) + "/.hemodpd_history";
      using_history();
      if (!history_.empty()) read_history(history_.c_str());
      static char breaks[] = " \t\n\"\\'`@$><=;|&{(,)}[]+-*/%^~#";
      rl_basic_word_break_characters = breaks;
      rl_completer_word_break_characters = breaks;
      rl_completion_append_character = '\0';
      rl_attempted_completion_function = completeWord;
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
  completionState = L;
  LineReader reader;
  if (reader.tty()) {
    lua_getglobal(L, "require");
    lua_pushstring(L, "hemodpd");
    if (lua_pcall(L, 1, 1, 0) == LUA_OK) {
      lua_getfield(L, -1, "version");
      std::printf("hemodpd %s (%s); the module is loaded as 'hd'. Ctrl-D quits.\n",
                  lua_tostring(L, -1), LUA_RELEASE);
      lua_pop(L, 1);
      lua_getfield(L, -1, "help");
      lua_setglobal(L, "help");
      lua_setglobal(L, "hd");
      std::printf("help() for help, help(x) for a function or an object; Tab completes names.\n");
    } else {
      reportError(L);
    }
  } else {
    // piped sessions see the same 'hd' global, quietly
    luaL_dostring(L, "hd = require 'hemodpd'; help = hd.help");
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
