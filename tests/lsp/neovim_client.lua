-- A real client of `slp lsp` (tests/lsp/neovim_test.sh): headless Neovim 0.7 opens a program with
-- a misspelt state, starts the server with vim.lsp.start_client, waits for the diagnostic and
-- checks its place and message, asks for the hover and the definition of the actuator, and quits:
-- status 0 when every check held, else 1 with the reasons on standard error.
local slp = os.getenv('SLP')
local program = os.getenv('PROGRAM')
local failures = {}
local function check(ok, what)
  if not ok then table.insert(failures, what) end
end

vim.cmd('edit ' .. vim.fn.fnameescape(program))
local buffer = vim.api.nvim_get_current_buf()
local client_id = vim.lsp.start_client({
  name = 'slp',
  cmd = { slp, 'lsp' },
  root_dir = vim.fn.fnamemodify(program, ':h'),
})
check(client_id ~= nil, 'the server did not start')
vim.lsp.buf_attach_client(buffer, client_id)

-- A guard against a server that never answers, not a measure: a diagnostic arrives in
-- milliseconds.
local arrived = vim.wait(60000, function() return #vim.diagnostic.get(buffer) > 0 end, 20)
check(arrived, 'no diagnostic arrived')
local diagnostics = vim.diagnostic.get(buffer)
if arrived then
  local d = diagnostics[1]
  -- Line 4 (0-based 3), column 14 (0-based 13): `strat` in `MOVE puma TO strat`.
  check(d.lnum == 3 and d.col == 13, string.format('the diagnostic is at %d:%d, not 3:13', d.lnum, d.col))
  check(d.message == 'unknown state `strat`; did you mean `START`?', 'the message is ' .. d.message)
  check(d.severity == vim.diagnostic.severity.ERROR, 'the diagnostic is no error')
end

local client = vim.lsp.get_client_by_id(client_id)
local position = { textDocument = { uri = vim.uri_from_bufnr(buffer) }, position = { line = 3, character = 6 } }
local hover = client.request_sync('textDocument/hover', position, 60000, buffer)
check(hover and hover.result and hover.result.contents.value:find('**actuator** `puma`', 1, true) == 1,
      'the hover of `puma` is ' .. vim.inspect(hover))
local definition = client.request_sync('textDocument/definition', position, 60000, buffer)
local target = definition and definition.result and definition.result[1]
check(target and target.uri:match('layup%.itask$') ~= nil, 'the definition of `puma` is ' .. vim.inspect(definition))

client.stop()
if #failures > 0 then
  io.stderr:write('neovim_client: ' .. table.concat(failures, '\nneovim_client: ') .. '\n')
  vim.cmd('cquit 1')
else
  io.stdout:write('neovim_client: diagnostic, hover and definition as expected\n')
  vim.cmd('qall!')
end
